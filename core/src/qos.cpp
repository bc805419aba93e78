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
//    period); Cyclone 0.5 ms: it acknowledges through piggybacked
//    heartbeats, so 0.5 ms cost nothing loss-free and cut a step under 5%
//    loss by ~20% against 1 ms (docs/performance.md).
//    RELIABLE/KEEP_ALL are untouched: this changes how fast repair happens,
//    never whether it does. Cyclone configures heartbeats per domain, so its
//    backend takes the shortest period and the shortest delays of this table.
//  - Fast DDS data sharing off, so both vendors take the same network path.
TopicQos topic_qos(Topic topic) {
  TopicQos qos;
  qos.reliable = true;
  qos.keep_all = true;
  qos.max_samples = 100000;
  qos.heartbeat = std::chrono::microseconds(1000);
  qos.cyclone_heartbeat = std::chrono::microseconds(500);
  qos.nack_response_delay = std::chrono::microseconds(0);
  qos.heartbeat_response_delay = std::chrono::microseconds(0);
  qos.data_sharing = false;
  if (topic == Topic::kReady) qos.durability = Durability::kTransientLocal;
  return qos;
}

}  // namespace resbed
