/// @file messages.hpp
/// Plain C++ messages exchanged between resbed processes. These are the
/// only types the code above the transport sees; the IDL-generated types of
/// each DDS vendor stay inside that vendor's backend, which converts to and
/// from these structs field by field (see idl/resbed.idl, same field order).
/// Each struct lists its fields once, in serialize() (message_fields.hpp):
/// both backends' converters and the tests' comparisons walk that list, so a
/// new field is a member, a line in serialize() and a member in the IDL.
///
/// Every sample carries the lockstep step number, the sim time of that step
/// and the id of the process that wrote it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "resbed/message_fields.hpp"

namespace resbed {

/// Process ids on the wire. Agents are 1..N (thesis numbering); the other
/// roles have fixed ids.
namespace node_id {
constexpr int32_t kCoordinator = -1;
constexpr int32_t kPlant = 0;
constexpr int32_t kAttacker = 1000;
}  // namespace node_id

/// Common header of every sample.
struct Header {
  uint32_t step = 0;      ///< lockstep step k in which the sample was written
  double sim_time = 0.0;  ///< t_k = k * step_size [s]
  int32_t sender = 0;     ///< node id of the original writer
  /// Step in which the receiver consumes the sample. Set by the writer to
  /// the protocol's default (measurements: step; messages and actuation:
  /// step + 1); the attacker middlebox may change it (delay attacks).
  uint32_t delivery_step = 0;

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(step));
    a.visit(RESBED_MESSAGE_FIELD(sim_time));
    a.visit(RESBED_MESSAGE_FIELD(sender));
    a.visit(RESBED_MESSAGE_FIELD(delivery_step));
  }
};

/// Plant -> agent measurement of one sensor channel, sampled at t_k.
struct Measurement {
  Header header;
  int32_t sensor = 0;    ///< agent id the sensor belongs to (1..N)
  int32_t channel = 0;   ///< channel index within that sensor (0-based)
  std::vector<double> values;

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(sensor));
    a.visit(RESBED_MESSAGE_FIELD(channel));
    a.visit(RESBED_MESSAGE_FIELD(values));
  }
};

/// Kind of an agent-to-agent message.
enum class AgentMessageKind : int32_t {
  kEstimate = 0,  ///< payload: the estimate/transmitted signal of the sender
  kAck = 1,       ///< payload empty; acknowledges the estimate of `acked_step`
};

/// Agent i -> agent j message, sent in step k, delivered in step k+1.
struct AgentMessage {
  Header header;          ///< header.sender = i
  int32_t receiver = 0;   ///< j
  AgentMessageKind kind = AgentMessageKind::kEstimate;
  uint32_t acked_step = 0;  ///< for kAck: step of the acknowledged estimate
  std::vector<double> values;

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(receiver));
    a.visit(RESBED_MESSAGE_FIELD(kind));
    a.visit(RESBED_MESSAGE_FIELD(acked_step));
    a.visit(RESBED_MESSAGE_FIELD(values));
  }
};

/// Agent -> plant actuation of one input channel computed in step k and
/// held by the plant on [t_k, t_{k+1}).
struct Actuation {
  Header header;
  int32_t channel = 0;  ///< plant input channel (0-based)
  std::vector<double> values;

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(channel));
    a.visit(RESBED_MESSAGE_FIELD(values));
  }
};

/// Lockstep control: the coordinator starts the run (step 0) once every
/// process is ready, or ends it. It does not open the steps one by one: a
/// process advances as soon as its input set of a step is complete.
struct StepCommand {
  Header header;       ///< sender = coordinator; header.step: 0 (start) or the steps completed (stop)
  bool stop = false;   ///< true: the run is over (or aborted); exit cleanly

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(stop));
  }
};

/// Progress report of a process to the coordinator, off the critical path:
/// written when the process has completed its last step, and otherwise at
/// most every lockstep.progress interval of wall time (also while it waits),
/// so that the coordinator sees every live process and names a silent one.
struct Progress {
  Header header;          ///< sender = the reporting process; header.step = steps completed
  std::string waiting;    ///< what it waits for now ("" once done), for failure messages
  uint32_t deadline_misses = 0;  ///< steps it finished after their real-time deadline (0 unless paced)

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(waiting));
    a.visit(RESBED_MESSAGE_FIELD(deadline_misses));
  }
};

/// One DDS sample per sender, receiver and phase: every link sample of one
/// step that goes from `header.sender` to `receiver` (docs/lockstep.md).
///  - sent frames (plant -> middlebox, agent i -> middlebox): header.step = k,
///    the step in which they were written; all of the sender's samples of k.
///  - delivered frames (middlebox -> agent i, middlebox -> plant):
///    header.step = the delivery step d; every sample the middlebox delivers
///    to `receiver` for step d, and nothing else. A receiver's input set for
///    d is exactly its one frame of d: the frame is its own count.
/// The per-link accounting stays per sample (the middlebox decides on every
/// sample of a frame on its own link).
///
/// A frame may cover several consecutive steps, header.step to
/// header.step + steps - 1: a plant without inputs that runs ahead sends
/// the measurements of several steps in one frame, and the middlebox its
/// (empty) delivered frames of several delivery steps in one
/// (docs/lockstep.md, "A plant without inputs"). Each sample keeps its own
/// step and delivery step; a receiver files it under its delivery step.
///
/// A plant frame with actuations is an early frame (docs/lockstep.md, "It
/// sends the speculated measurements early"): the measurements of one step
/// from a speculated interval, and, as actuations, the value of every input
/// channel they assume. The middlebox takes it as the plant's frame of that
/// step only if the actuation it delivers for the step keeps those values.
struct StepFrame {
  Header header;
  int32_t receiver = 0;  ///< node id of the receiver (node_id::kAttacker for sent frames)
  std::vector<Measurement> measurements;
  std::vector<AgentMessage> messages;
  std::vector<Actuation> actuations;
  uint32_t steps = 1;    ///< consecutive steps covered, from header.step (>= 1)

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(receiver));
    a.visit(RESBED_MESSAGE_FIELD(measurements));
    a.visit(RESBED_MESSAGE_FIELD(messages));
    a.visit(RESBED_MESSAGE_FIELD(actuations));
    a.visit(RESBED_MESSAGE_FIELD(steps));
  }
};

/// Discovery barrier: written (TRANSIENT_LOCAL) once all of a process'
/// readers and writers are matched.
struct Ready {
  Header header;
  std::string role;  ///< "plant", "agent", "attacker", "coordinator"

  template <class Archive>
  void serialize(Archive& a) {
    a.visit(RESBED_MESSAGE_FIELD(header));
    a.visit(RESBED_MESSAGE_FIELD(role));
  }
};

}  // namespace resbed
