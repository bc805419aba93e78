/// @file fastdds_wire.cpp
/// Field-by-field conversion between resbed:: messages and the fastddsgen types.
#include "fastdds_wire.hpp"

#include <string>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "resbed/errors.hpp"
#include "resbedPubSubTypes.h"

namespace resbed::fastdds_wire {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

resbed_wire::Header to_wire(const Header& h) {
  resbed_wire::Header w;
  w.step(h.step);
  w.sim_time(h.sim_time);
  w.sender(h.sender);
  w.delivery_step(h.delivery_step);
  return w;
}

Header from_wire(const resbed_wire::Header& w) {
  Header h;
  h.step = w.step();
  h.sim_time = w.sim_time();
  h.sender = w.sender();
  h.delivery_step = w.delivery_step();
  return h;
}

resbed_wire::Measurement to_wire(const Measurement& m) {
  resbed_wire::Measurement w;
  w.header(to_wire(m.header));
  w.sensor(m.sensor);
  w.channel(m.channel);
  w.values(m.values);
  return w;
}

Measurement from_wire(const resbed_wire::Measurement& w) {
  Measurement m;
  m.header = from_wire(w.header());
  m.sensor = w.sensor();
  m.channel = w.channel();
  m.values = w.values();
  return m;
}

resbed_wire::AgentMessage to_wire(const AgentMessage& m) {
  resbed_wire::AgentMessage w;
  w.header(to_wire(m.header));
  w.receiver(m.receiver);
  w.kind(static_cast<int32_t>(m.kind));
  w.acked_step(m.acked_step);
  w.values(m.values);
  return w;
}

AgentMessage from_wire(const resbed_wire::AgentMessage& w) {
  AgentMessage m;
  m.header = from_wire(w.header());
  m.receiver = w.receiver();
  m.kind = static_cast<AgentMessageKind>(w.kind());
  m.acked_step = w.acked_step();
  m.values = w.values();
  return m;
}

resbed_wire::Actuation to_wire(const Actuation& m) {
  resbed_wire::Actuation w;
  w.header(to_wire(m.header));
  w.channel(m.channel);
  w.values(m.values);
  return w;
}

Actuation from_wire(const resbed_wire::Actuation& w) {
  Actuation m;
  m.header = from_wire(w.header());
  m.channel = w.channel();
  m.values = w.values();
  return m;
}

resbed_wire::StepCommand to_wire(const StepCommand& m) {
  resbed_wire::StepCommand w;
  w.header(to_wire(m.header));
  w.stop(m.stop);
  return w;
}

StepCommand from_wire(const resbed_wire::StepCommand& w) {
  StepCommand m;
  m.header = from_wire(w.header());
  m.stop = w.stop();
  return m;
}

resbed_wire::Progress to_wire(const Progress& m) {
  resbed_wire::Progress w;
  w.header(to_wire(m.header));
  w.waiting(m.waiting);
  w.deadline_misses(m.deadline_misses);
  return w;
}

Progress from_wire(const resbed_wire::Progress& w) {
  Progress m;
  m.header = from_wire(w.header());
  m.waiting = w.waiting();
  m.deadline_misses = w.deadline_misses();
  return m;
}

template <class W, class P>
std::vector<W> sequence_to_wire(const std::vector<P>& in) {
  std::vector<W> out;
  out.reserve(in.size());
  for (const P& p : in) out.push_back(to_wire(p));
  return out;
}

template <class P, class W>
std::vector<P> sequence_from_wire(const std::vector<W>& in) {
  std::vector<P> out;
  out.reserve(in.size());
  for (const W& w : in) out.push_back(from_wire(w));
  return out;
}

resbed_wire::StepFrame to_wire(const StepFrame& m) {
  resbed_wire::StepFrame w;
  w.header(to_wire(m.header));
  w.receiver(m.receiver);
  w.steps(m.steps);
  w.measurements(sequence_to_wire<resbed_wire::Measurement>(m.measurements));
  w.messages(sequence_to_wire<resbed_wire::AgentMessage>(m.messages));
  w.actuations(sequence_to_wire<resbed_wire::Actuation>(m.actuations));
  return w;
}

StepFrame from_wire(const resbed_wire::StepFrame& w) {
  StepFrame m;
  m.header = from_wire(w.header());
  m.receiver = w.receiver();
  m.steps = w.steps();
  m.measurements = sequence_from_wire<Measurement>(w.measurements());
  m.messages = sequence_from_wire<AgentMessage>(w.messages());
  m.actuations = sequence_from_wire<Actuation>(w.actuations());
  return m;
}

resbed_wire::Ready to_wire(const Ready& m) {
  resbed_wire::Ready w;
  w.header(to_wire(m.header));
  w.role(m.role);
  return w;
}

Ready from_wire(const resbed_wire::Ready& w) {
  Ready m;
  m.header = from_wire(w.header());
  m.role = w.role();
  return m;
}

template <typename Plain, typename Wire, typename PubSubType>
class CodecOf final : public Codec {
 public:
  dds::TypeSupport make_type_support() const override { return dds::TypeSupport(new PubSubType()); }

  ReturnCode_t write(dds::DataWriter& writer, const AnyMessage& message) const override {
    Wire sample = to_wire(std::get<Plain>(message));
    return writer.write(&sample, dds::HANDLE_NIL);
  }

  ReturnCode_t take(dds::DataReader& reader, std::optional<AnyMessage>& out) const override {
    Wire sample;
    dds::SampleInfo info;
    ReturnCode_t rc = reader.take_next_sample(&sample, &info);
    out.reset();
    if (rc == ReturnCode_t::RETCODE_OK && info.valid_data) out.emplace(from_wire(sample));
    return rc;
  }
};

}  // namespace

const Codec& codec_for(Topic topic) {
  static const CodecOf<StepCommand, resbed_wire::StepCommand, resbed_wire::StepCommandPubSubType> step_command;
  static const CodecOf<Progress, resbed_wire::Progress, resbed_wire::ProgressPubSubType> progress;
  static const CodecOf<Ready, resbed_wire::Ready, resbed_wire::ReadyPubSubType> ready;
  static const CodecOf<StepFrame, resbed_wire::StepFrame, resbed_wire::StepFramePubSubType> step_frame;
  switch (topic) {
    case Topic::kControl: return step_command;
    case Topic::kProgress: return progress;
    case Topic::kReady: return ready;
    case Topic::kFrameSent:
    case Topic::kFrameDelivered: return step_frame;
  }
  throw TransportError("fastdds: unknown topic id " + std::to_string(static_cast<int>(topic)));
}

}  // namespace resbed::fastdds_wire
