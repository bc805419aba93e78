/// @file node.hpp
/// A node is one process' worth of work in a run (plant, attacker, one
/// agent). It talks only through its Transport, so the same node runs as
/// its own process (DDS backends) or as a thread of the launcher (inproc).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "resbed/lockstep.hpp"
#include "resbed/realtime_pacing.hpp"
#include "resbed/scenario.hpp"
#include "resbed/transport.hpp"

namespace resbed {

class Node {
 public:
  virtual ~Node() = default;
  /// Joins the run (discovery barrier) and processes steps until the
  /// coordinator's stop command. Returns normally on stop or when the inbox
  /// is closed (signal); throws RunError/TransportError on failure. Traces
  /// are flushed row by row, and the node's stats file is written on every
  /// exit path that has completed at least the barrier.
  virtual void run() = 0;
};

/// Where a run's outputs go: DIR/traces, DIR/stats, DIR/logs.
struct RunPaths {
  std::string out_dir;
  std::string traces() const { return out_dir + "/traces"; }
  std::string stats() const { return out_dir + "/stats"; }
  std::string logs() const { return out_dir + "/logs"; }
};

struct NodeContext {
  const Scenario& scenario;
  Transport& transport;
  RunPaths paths;
  /// --realtime: paces the plant against the wall clock (realtime_pacing.hpp);
  /// the other processes follow the lockstep. Off by default.
  RealtimeOptions realtime{};
};

/// `agent_id`: for an agent process, its group (process_layout.hpp; with one
/// agent per process the agent's id); for a middlebox its number 1..M; 0
/// for the plant.
using NodeFactory = std::function<std::unique_ptr<Node>(const NodeContext&, int agent_id)>;

/// main() of a process binary: parses `--scenario FILE --out DIR
/// --transport NAME [--domain N] [--id I | --group G] [--middlebox M]`, blocks signals, loads the
/// scenario, opens the transport, runs the node. Exit codes: 0 done or
/// stopped, 1 run failure, 2 bad input.
int node_main(int argc, char** argv, Role role, const NodeFactory& factory);

}  // namespace resbed
