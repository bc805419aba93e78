#include "resbed/lockstep.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <tuple>

#include "resbed/errors.hpp"

namespace resbed {

Header make_header(uint32_t step, double step_size, int32_t sender, uint32_t delivery_step) {
  Header h;
  h.step = step;
  h.sim_time = step * step_size;
  h.sender = sender;
  h.delivery_step = delivery_step;
  return h;
}

std::chrono::milliseconds step_timeout(const LockstepSpec& spec) {
  return std::chrono::milliseconds(static_cast<int64_t>(spec.step_timeout_s * 1000));
}

std::chrono::milliseconds discovery_timeout(const LockstepSpec& spec) {
  return std::chrono::milliseconds(static_cast<int64_t>(spec.discovery_timeout_s * 1000));
}

std::string node_name(Role role, int agent_id) {
  switch (role) {
    case Role::kCoordinator: return "coordinator";
    case Role::kPlant: return "plant";
    case Role::kAttacker: return "attacker";
    case Role::kAgent: return "agent-" + std::to_string(agent_id);
  }
  return "unknown";
}

int32_t node_id_of(Role role, int agent_id) {
  switch (role) {
    case Role::kCoordinator: return node_id::kCoordinator;
    case Role::kPlant: return node_id::kPlant;
    case Role::kAttacker: return node_id::kAttacker;
    case Role::kAgent: return agent_id;
  }
  return -2;
}

std::string node_name_of_id(int32_t id) {
  if (id == node_id::kCoordinator) return "coordinator";
  if (id == node_id::kPlant) return "plant";
  if (id == node_id::kAttacker) return "attacker";
  return "agent-" + std::to_string(id);
}

std::vector<int32_t> process_ids(int agent_count) {
  std::vector<int32_t> ids{node_id::kPlant, node_id::kAttacker};
  for (int i = 1; i <= agent_count; ++i) ids.push_back(i);
  std::sort(ids.begin(), ids.end());
  return ids;
}

Endpoints endpoints_for(Role role, int agent_count) {
  const int n = agent_count;
  Endpoints e;
  auto& wr = e.expect.readers_per_written_topic;
  auto& rd = e.expect.writers_per_read_topic;
  switch (role) {
    case Role::kCoordinator:
      e.writes = {Topic::kControl};
      e.reads = {Topic::kAck, Topic::kReady};
      wr[Topic::kControl] = n + 2;
      rd[Topic::kAck] = n + 2;
      rd[Topic::kReady] = n + 2;
      break;
    case Role::kPlant:
      e.writes = {Topic::kMeasurementSent, Topic::kAck, Topic::kReady};
      e.reads = {Topic::kControl, Topic::kActuationDelivered, TopicKey(Topic::kDeliveryReport, node_id::kPlant)};
      wr[Topic::kMeasurementSent] = 1;
      wr[Topic::kAck] = 2;
      wr[Topic::kReady] = 1;
      for (const TopicKey& t : e.reads) rd[t] = 1;
      break;
    case Role::kAgent:
      // Agent endpoints are qualified per agent id by endpoints_for_agent().
      e.writes = {Topic::kMessageSent, Topic::kActuationSent, Topic::kAck, Topic::kReady};
      e.reads = {Topic::kControl, Topic::kMeasurementDelivered, Topic::kMessageDelivered, Topic::kDeliveryReport};
      wr[Topic::kMessageSent] = 1;
      wr[Topic::kActuationSent] = 1;
      wr[Topic::kAck] = 2;
      wr[Topic::kReady] = 1;
      for (const TopicKey& t : e.reads) rd[t] = 1;
      break;
    case Role::kAttacker:
      e.writes = {Topic::kActuationDelivered, TopicKey(Topic::kDeliveryReport, node_id::kPlant), Topic::kAck,
                  Topic::kReady};
      for (int i = 1; i <= n; ++i)
        for (Topic t : {Topic::kMeasurementDelivered, Topic::kMessageDelivered, Topic::kDeliveryReport})
          e.writes.emplace_back(t, i);
      e.reads = {Topic::kControl, Topic::kMeasurementSent, Topic::kMessageSent, Topic::kActuationSent,
                 Topic::kAck};
      for (const TopicKey& t : e.writes) wr[t] = 1;
      rd[Topic::kControl] = 1;
      rd[Topic::kMeasurementSent] = 1;
      rd[Topic::kMessageSent] = n;
      rd[Topic::kActuationSent] = n;
      rd[Topic::kAck] = n + 1;
      break;
  }
  return e;
}

Endpoints endpoints_for_agent(int agent_id, int agent_count) {
  Endpoints e = endpoints_for(Role::kAgent, agent_count);
  auto qualify = [agent_id](TopicKey key) {
    if (key.topic == Topic::kMeasurementDelivered || key.topic == Topic::kMessageDelivered ||
        key.topic == Topic::kDeliveryReport)
      key.receiver = agent_id;
    return key;
  };
  for (TopicKey& key : e.reads) key = qualify(key);
  std::map<TopicKey, int> qualified;
  for (const auto& [key, count] : e.expect.writers_per_read_topic) qualified[qualify(key)] = count;
  e.expect.writers_per_read_topic = qualified;
  return e;
}

void join_run(Transport& transport, Role role, int agent_id, int agent_count,
              std::chrono::milliseconds timeout) {
  const Endpoints endpoints =
      role == Role::kAgent ? endpoints_for_agent(agent_id, agent_count) : endpoints_for(role, agent_count);
  transport.open(endpoints.writes, endpoints.reads);
  // Waits in slices of at most 100 ms, so that a closed inbox (a signal, or
  // the launcher seeing another process die) ends discovery at once instead
  // of after the whole timeout (docs/failure-modes.md).
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + timeout;
  for (;;) {
    if (transport.inbox().closed()) throw StopRequested{};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    try {
      transport.wait_matched(endpoints.expect, std::clamp(left, std::chrono::milliseconds(0), std::chrono::milliseconds(100)));
      break;
    } catch (const TransportError& e) {
      if (std::chrono::steady_clock::now() < deadline) continue;
      // The message of the last slice, with the whole wait in it.
      std::string text = e.what();
      const std::string after = " timed out after ";
      if (const auto at = text.find(after); at != std::string::npos)
        if (const auto end = text.find(" ms", at + after.size()); end != std::string::npos)
          text.replace(at + after.size(), end - at - after.size(), std::to_string(timeout.count()));
      throw TransportError(text);
    }
  }
  if (role == Role::kCoordinator) return;
  Ready ready;
  ready.header.sender = node_id_of(role, agent_id);
  ready.role = node_name(role, agent_id);
  transport.write(Topic::kReady, ready);
}

Received receive_or_fail(Transport& transport, std::chrono::steady_clock::time_point deadline,
                         const std::string& what) {
  std::optional<Received> received = transport.inbox().pop_until(deadline);
  if (received) return std::move(*received);
  if (transport.inbox().closed()) throw StopRequested{};
  throw RunError("timed out " + what);
}

// ---------------------------------------------------------------- collector

bool DeliveryCollector::accept(const Received& received) {
  if (received.topic == Topic::kMeasurementDelivered) {
    const auto& m = std::get<Measurement>(received.message);
    if (m.sensor != receiver_) return false;
    pending_[m.header.delivery_step].measurements.push_back(m);
    return true;
  }
  if (received.topic == Topic::kMessageDelivered) {
    const auto& m = std::get<AgentMessage>(received.message);
    if (m.receiver != receiver_) return false;
    pending_[m.header.delivery_step].messages.push_back(m);
    return true;
  }
  if (received.topic == Topic::kActuationDelivered) {
    if (receiver_ != node_id::kPlant) return false;
    const auto& a = std::get<Actuation>(received.message);
    pending_[a.header.delivery_step].actuations.push_back(a);
    return true;
  }
  if (received.topic == Topic::kDeliveryReport) {
    const auto& r = std::get<DeliveryReport>(received.message);
    if (r.receiver != receiver_) return false;
    reports_[r.header.step] = r;
    return true;
  }
  return false;
}

bool DeliveryCollector::complete(uint32_t step) const {
  auto report = reports_.find(step);
  if (report == reports_.end()) return false;
  auto pending = pending_.find(step);
  const std::size_t have_m = pending == pending_.end() ? 0 : pending->second.measurements.size();
  const std::size_t have_g = pending == pending_.end() ? 0 : pending->second.messages.size();
  const std::size_t have_a = pending == pending_.end() ? 0 : pending->second.actuations.size();
  const auto& r = report->second;
  if (have_m > r.measurements || have_g > r.messages || have_a > r.actuations) {
    std::ostringstream os;
    os << node_name_of_id(receiver_) << ": step " << step << ": received more samples than reported ("
       << have_m << "/" << r.measurements << " measurements, " << have_g << "/" << r.messages << " messages, "
       << have_a << "/" << r.actuations << " actuations)";
    throw RunError(os.str());
  }
  return have_m == r.measurements && have_g == r.messages && have_a == r.actuations;
}

DeliveryCollector::StepSet DeliveryCollector::take(uint32_t step) {
  StepSet set;
  if (auto it = pending_.find(step); it != pending_.end()) {
    set = std::move(it->second);
    pending_.erase(it);
  }
  reports_.erase(step);
  std::sort(set.measurements.begin(), set.measurements.end(), [](const Measurement& a, const Measurement& b) {
    return std::tie(a.sensor, a.channel, a.header.step) < std::tie(b.sensor, b.channel, b.header.step);
  });
  std::sort(set.messages.begin(), set.messages.end(), [](const AgentMessage& a, const AgentMessage& b) {
    return std::tuple(a.header.sender, static_cast<int>(a.kind), a.header.step, a.acked_step) <
           std::tuple(b.header.sender, static_cast<int>(b.kind), b.header.step, b.acked_step);
  });
  std::sort(set.actuations.begin(), set.actuations.end(), [](const Actuation& a, const Actuation& b) {
    return std::tie(a.channel, a.header.sender, a.header.step) < std::tie(b.channel, b.header.sender, b.header.step);
  });
  return set;
}

// -------------------------------------------------------------- coordinator

Coordinator::Coordinator(Transport& transport, int agent_count, double step_size, uint32_t steps,
                         std::chrono::milliseconds step_timeout)
    : transport_(transport),
      agent_count_(agent_count),
      step_size_(step_size),
      steps_(steps),
      step_timeout_(step_timeout) {}

void Coordinator::wait_ready(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::set<int32_t> waiting;
  for (int32_t id : process_ids(agent_count_)) waiting.insert(id);
  while (!waiting.empty()) {
    std::optional<Received> received = transport_.inbox().pop_until(deadline);
    if (!received) {
      if (transport_.inbox().closed()) throw StopRequested{};
      std::string names;
      for (int32_t id : waiting) names += (names.empty() ? "" : ", ") + node_name_of_id(id);
      throw RunError("discovery barrier timed out: never ready: " + names);
    }
    if (received->topic == Topic::kReady) waiting.erase(std::get<Ready>(received->message).header.sender);
    // Acks cannot arrive before step 0 is opened; anything else is ignored.
  }
}

uint32_t Coordinator::run(const ProgressFn& progress) {
  const std::vector<int32_t> ids = process_ids(agent_count_);
  for (uint32_t k = 0; k < steps_; ++k) {
    StepCommand command;
    command.header = make_header(k, step_size_, node_id::kCoordinator, k);
    transport_.write(Topic::kControl, command);

    std::set<int32_t> waiting(ids.begin(), ids.end());
    const auto deadline = std::chrono::steady_clock::now() + step_timeout_;
    while (!waiting.empty()) {
      std::optional<Received> received = transport_.inbox().pop_until(deadline);
      if (!received) {
        if (transport_.inbox().closed()) throw StopRequested{};
        std::string names;
        for (int32_t id : waiting) names += (names.empty() ? "" : ", ") + node_name_of_id(id);
        std::ostringstream os;
        os << "step " << k << " (t = " << command.header.sim_time << " s) did not complete within "
           << step_timeout_.count() / 1000.0 << " s: no acknowledgement from " << names;
        throw RunError(os.str());
      }
      if (received->topic != Topic::kAck) continue;
      const auto& ack = std::get<StepAck>(received->message);
      if (ack.header.step == k) waiting.erase(ack.header.sender);
    }
    completed_ = k + 1;
    if (progress) progress(Progress{k, steps_, command.header.sim_time});
  }
  return completed_;
}

void Coordinator::stop() {
  if (stopped_) return;
  stopped_ = true;
  StepCommand command;
  command.header = make_header(completed_, step_size_, node_id::kCoordinator, completed_);
  command.stop = true;
  transport_.write(Topic::kControl, command);
}

}  // namespace resbed
