#include "resbed/qos.hpp"

namespace resbed {

// The one QoS table of resbed (see docs/lockstep.md for why).
//  - Everything is RELIABLE + KEEP_ALL: the lockstep protocol counts samples,
//    so a sample lost by the middleware would stall a step (and a DoS drop is
//    the attacker's decision, never the network's).
//  - Ready is TRANSIENT_LOCAL + KEEP_ALL: a process that matches late still
//    sees every earlier "ready" (the discovery barrier). Not KEEP_LAST(1):
//    the topic is unkeyed, so a depth-1 reader history would keep one
//    sample in all, and a burst of readies from several writers would lose
//    all but the last.
//  - Repair tuned for loss (issue 11). In lockstep a writer has nothing more
//    to send until the step completes, so a lost packet is only noticed at the
//    writer's next heartbeat: one lost sample costs a heartbeat period plus
//    the NACK/heartbeat response delays. Hence short heartbeats (Fast DDS
//    default 3 s; Cyclone 100 ms) and zero response delays (Fast DDS default
//    5 ms each; Cyclone's NackDelay 100 ms). Heartbeats go out only while a
//    writer has unacknowledged data. Fast DDS 1 ms: its writers heartbeat
//    every period in lockstep and each heartbeat is answered, so 0.5 ms made
//    a loss-free flagship step ~20% slower (two more datagrams per writer and
//    period).
//    Cyclone 0.6 ms with a 256 KiB writer-history watermark: a Cyclone writer
//    piggybacks a heartbeat on every data packet and asks for an
//    acknowledgement only when a write comes 0.8 period or more after its
//    previous one, when nothing was written for a whole period (the periodic
//    heartbeat, which also finds a lost packet), or when half the watermark
//    is unacknowledged. A lockstep writer writes once per step, so loss-free
//    a step shorter than 0.8 period is never acknowledged by time; a step
//    near it (chapter 4 at 0.5 ms: 12.5-16 datagrams per step for 10
//    frames, and timed-event wake-ups) is acknowledged every few steps.
//    0.6 ms moves that edge above chapter 4's step (10.5 datagrams per
//    step; futex calls 11-20 -> 6.5) and costs the flagship
//    under 5% loss 2.1x its loss-free step (0.7 ms: 2.2x, 0.75 ms: 2.3x,
//    1 ms: 3.3x; 3 alternating runs each, docs/performance.md). The watermark
//    is what acknowledges a writer that time never does: KEEP_ALL keeps every
//    unacknowledged sample, and with Cyclone's 8 MB the history of every
//    writer grew with the run (a flagship at 1 ms: 17% slower from the page
//    faults and allocations). 256 KiB fixed: an acknowledgement after 128 KiB,
//    and dds_write blocks only beyond 256 KiB, that is when hundreds of frames
//    in a row stayed unacknowledged. Not adaptive: Cyclone's adaptive
//    watermark blocked a write (dds_write Timeout) within 200 steps at 5%
//    loss. A write that blocks on the listener thread waits for
//    acknowledgements only that thread can process.
//    RELIABLE/KEEP_ALL are untouched: this changes how fast repair happens,
//    never whether it does. Cyclone configures heartbeats per domain, so its
//    backend takes the shortest period and the shortest delays of this table.
//    These are the periods of a run of up to 12 lockstep nodes; a larger run
//    stretches both in proportion to its nodes (run_heartbeat() below).
//  - Fast DDS data sharing off, so both vendors take the same network path.
TopicQos topic_qos(Topic topic) {
  TopicQos qos;
  qos.reliable = true;
  qos.keep_all = true;
  qos.max_samples = 100000;
  qos.heartbeat = std::chrono::microseconds(1000);
  qos.cyclone_heartbeat = std::chrono::microseconds(600);
  qos.cyclone_whc_high_bytes = 256 * 1024;
  qos.nack_response_delay = std::chrono::microseconds(0);
  qos.heartbeat_response_delay = std::chrono::microseconds(0);
  qos.data_sharing = false;
  if (topic == Topic::kReady) qos.durability = Durability::kTransientLocal;
  return qos;
}

std::chrono::microseconds run_heartbeat(std::chrono::microseconds table_period, int nodes) {
  if (nodes <= kNodesAtTablePeriod) return table_period;
  return std::chrono::microseconds(table_period.count() * nodes / kNodesAtTablePeriod);
}

// The same stretch as run_heartbeat's, by the participants a hub serves.
std::chrono::microseconds hub_heartbeat(std::chrono::microseconds run_period, int participants) {
  return run_heartbeat(run_period, participants);
}

namespace {
/// The participants a transport's index limit was sized for.
int indexed_participants(const TransportOptions& options) {
  return options.participant_index_limit - kParticipantIndexHeadroom;
}
}  // namespace

int hub_served_participants(const TransportOptions& options) {
  if (!options.run_participants.empty()) return static_cast<int>(options.run_participants.size());
  return indexed_participants(options);
}

int repair_run_size(const TransportOptions& options) {
  if (options.run_nodes > 0) return options.run_nodes;
  return indexed_participants(options);
}

}  // namespace resbed
