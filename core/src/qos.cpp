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
//  - Heartbeats every 10 ms: Fast DDS's 3 s default would turn one lost
//    packet into a multi-second stall.
//  - Fast DDS data sharing off, so both vendors take the same network path.
TopicQos topic_qos(Topic topic) {
  TopicQos qos;
  qos.reliable = true;
  qos.keep_all = true;
  qos.max_samples = 100000;
  qos.heartbeat = std::chrono::milliseconds(10);
  qos.data_sharing = false;
  if (topic == Topic::kReady) qos.durability = Durability::kTransientLocal;
  return qos;
}

}  // namespace resbed
