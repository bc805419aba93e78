#include "resbed/lockstep.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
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
    case Role::kAttacker: return ProcessLayout::middlebox_name(std::max(agent_id, 1));
    case Role::kAgent: return "agent-" + std::to_string(agent_id);
  }
  return "unknown";
}

int32_t node_id_of(Role role, int agent_id) {
  switch (role) {
    case Role::kCoordinator: return node_id::kCoordinator;
    case Role::kPlant: return node_id::kPlant;
    case Role::kAttacker: return ProcessLayout::middlebox_id(std::max(agent_id, 1));
    case Role::kAgent: return agent_id;
  }
  return -2;
}

std::string node_name_of_id(int32_t id) {
  if (id == node_id::kCoordinator) return "coordinator";
  if (id == node_id::kPlant) return "plant";
  if (id >= node_id::kAttacker && id < node_id::kAttacker + kMaxMiddleboxes)
    return ProcessLayout::middlebox_name(id - node_id::kAttacker + 1);
  return "agent-" + std::to_string(id);
}

std::string legitimate_writer(const TopicKey& topic, const AnyMessage& message) {
  switch (topic.topic) {
    case Topic::kControl: return node_name(Role::kCoordinator);
    case Topic::kFrameDelivered: return node_name(Role::kAttacker);
    case Topic::kFrameSent:
    case Topic::kProgress:
    case Topic::kReady: break;
  }
  return node_name_of_id(std::visit([](const auto& m) { return m.header.sender; }, message));
}

WriterRule legitimate_writer_of(const ProcessLayout& layout) {
  if (layout.agents_per_process() == 1 && layout.middleboxes() == 1) return legitimate_writer;
  return [layout](const TopicKey& topic, const AnyMessage& message) {
    // A delivered frame: the middlebox that owns its receiver.
    if (topic.topic == Topic::kFrameDelivered && topic.receiver != TopicKey::kShared &&
        (topic.receiver == node_id::kPlant || (topic.receiver >= 1 && topic.receiver <= layout.agent_count())))
      return ProcessLayout::middlebox_name(layout.middlebox_of(topic.receiver));
    const std::string writer = legitimate_writer(topic, message);
    const int32_t sender = std::visit([](const auto& m) { return m.header.sender; }, message);
    if (topic.topic == Topic::kControl || topic.topic == Topic::kFrameDelivered || sender < 1 ||
        sender > layout.agent_count())
      return writer;
    return layout.process_of_agent(sender);
  };
}

std::set<std::string> run_participant_names(const ProcessLayout& layout) {
  std::set<std::string> names{node_name(Role::kCoordinator)};
  for (const std::string& name : layout.process_names()) names.insert(name);
  return names;
}

Endpoints endpoints_in(const ProcessLayout& layout, Role role, int index) {
  const int n = layout.agent_count(), p = layout.agent_processes(), m = layout.middleboxes();
  Endpoints e;
  switch (role) {
    case Role::kCoordinator:
      e = endpoints_for(Role::kCoordinator, n, p);
      for (auto* counts : {&e.expect.readers_per_written_topic, &e.expect.writers_per_read_topic})
        for (auto& [topic, count] : *counts) count += m - 1;
      return e;
    case Role::kPlant: e = endpoints_for(Role::kPlant, n, p); break;
    case Role::kAgent: e = endpoints_for_agents(layout.agents_of(index), n); break;
    case Role::kAttacker: {
      e = endpoints_for(Role::kAttacker, n, p);
      auto owned = [&](const TopicKey& t) {
        return t.topic != Topic::kFrameDelivered || layout.owns(index, t.receiver);
      };
      std::vector<TopicKey> writes;
      std::map<TopicKey, int> expected;
      for (const TopicKey& t : e.writes)
        if (owned(t)) {
          writes.push_back(t);
          expected[t] = e.expect.readers_per_written_topic.at(t);
        }
      e.writes = writes;
      e.expect.readers_per_written_topic = expected;
      return e;
    }
  }
  // The plant and the agents: their sent frames reach every middlebox.
  e.expect.readers_per_written_topic[Topic::kFrameSent] = m;
  return e;
}

std::vector<int32_t> process_ids(const ProcessLayout& layout) {
  std::vector<int32_t> ids = process_ids(layout.agent_count());
  for (int m = 2; m <= layout.middleboxes(); ++m) ids.push_back(ProcessLayout::middlebox_id(m));
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int32_t> process_ids(int agent_count) {
  std::vector<int32_t> ids{node_id::kPlant, node_id::kAttacker};
  for (int i = 1; i <= agent_count; ++i) ids.push_back(i);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::chrono::milliseconds progress_interval(std::chrono::milliseconds step_timeout) {
  return std::clamp(step_timeout / 20, std::chrono::milliseconds(1), std::chrono::milliseconds(100));
}

Endpoints endpoints_for(Role role, int agent_count, int agent_processes) {
  const int n = agent_count;
  const int p = agent_processes > 0 ? agent_processes : agent_count;
  Endpoints e;
  auto& wr = e.expect.readers_per_written_topic;
  auto& rd = e.expect.writers_per_read_topic;
  switch (role) {
    case Role::kCoordinator:
      e.writes = {Topic::kControl};
      e.reads = {Topic::kProgress, Topic::kReady};
      wr[Topic::kControl] = p + 2;
      rd[Topic::kProgress] = p + 2;
      rd[Topic::kReady] = p + 2;
      break;
    case Role::kPlant:
    case Role::kAgent:
      // An agent's delivered topic is qualified by endpoints_for_agent().
      e.writes = {Topic::kFrameSent, Topic::kProgress, Topic::kReady};
      e.reads = {Topic::kControl, TopicKey(Topic::kFrameDelivered, node_id::kPlant)};
      for (const TopicKey& t : e.writes) wr[t] = 1;
      for (const TopicKey& t : e.reads) rd[t] = 1;
      break;
    case Role::kAttacker:
      e.writes = {TopicKey(Topic::kFrameDelivered, node_id::kPlant), Topic::kProgress, Topic::kReady};
      for (int i = 1; i <= n; ++i) e.writes.emplace_back(Topic::kFrameDelivered, i);
      e.reads = {Topic::kControl, Topic::kFrameSent};
      for (const TopicKey& t : e.writes) wr[t] = 1;
      rd[Topic::kControl] = 1;
      rd[Topic::kFrameSent] = p + 1;
      break;
  }
  return e;
}

Endpoints endpoints_for_agent(int agent_id, int agent_count) {
  Endpoints e = endpoints_for(Role::kAgent, agent_count);
  auto qualify = [agent_id](TopicKey key) {
    if (key.topic == Topic::kFrameDelivered) key.receiver = agent_id;
    return key;
  };
  for (TopicKey& key : e.reads) key = qualify(key);
  std::map<TopicKey, int> qualified;
  for (const auto& [key, count] : e.expect.writers_per_read_topic) qualified[qualify(key)] = count;
  e.expect.writers_per_read_topic = qualified;
  return e;
}

Endpoints endpoints_of(Role role, int agent_id, int agent_count, int agent_processes) {
  return role == Role::kAgent ? endpoints_for_agent(agent_id, agent_count)
                              : endpoints_for(role, agent_count, agent_processes);
}

Endpoints endpoints_for_agents(const std::vector<int>& agent_ids, int agent_count) {
  if (agent_ids.empty()) throw Error("endpoints_for_agents: a process hosts at least one agent");
  Endpoints e = endpoints_for_agent(agent_ids.front(), agent_count);
  for (std::size_t i = 1; i < agent_ids.size(); ++i) {
    const TopicKey delivered(Topic::kFrameDelivered, agent_ids[i]);
    e.reads.push_back(delivered);
    e.expect.writers_per_read_topic[delivered] = 1;
  }
  return e;
}

void join_run(Transport& transport, Role role, int agent_id, int agent_count,
              std::chrono::milliseconds timeout, int agent_processes) {
  const Endpoints endpoints = endpoints_of(role, agent_id, agent_count, agent_processes);
  transport.open(endpoints.writes, endpoints.reads);
  finish_join(transport, endpoints, role, agent_id, timeout);
}

void finish_join(Transport& transport, const Endpoints& endpoints, Role role, int agent_id,
                 std::chrono::milliseconds timeout) {
  std::vector<int32_t> ready_ids;
  if (role != Role::kCoordinator) ready_ids.push_back(node_id_of(role, agent_id));
  finish_join(transport, endpoints, ready_ids, timeout);
}

void finish_join(Transport& transport, const Endpoints& endpoints, const std::vector<int32_t>& ready_ids,
                 std::chrono::milliseconds timeout) {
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
  for (int32_t id : ready_ids) {
    Ready ready;
    ready.header.sender = id;
    ready.role = node_name_of_id(id);
    transport.write(Topic::kReady, ready);
  }
}

// ---------------------------------------------------------------- collector

bool plant_runs_ahead(const Scenario& scenario, bool paced_in_real_time) {
  return scenario.plant.descriptor.input_channel_sizes.empty() && !paced_in_real_time;
}

bool delivery_keeps_inputs(const std::vector<Actuation>& delivered, const std::vector<Actuation>& assumed) {
  return std::all_of(delivered.begin(), delivered.end(), [&](const Actuation& a) {
    return std::any_of(assumed.begin(), assumed.end(), [&](const Actuation& guess) {
      return guess.channel == a.channel && guess.values.size() == a.values.size() &&
             (a.values.empty() ||
              std::memcmp(guess.values.data(), a.values.data(), sizeof(double) * a.values.size()) == 0);
    });
  });
}

bool DeliveryCollector::accept(const Received& received) {
  if (received.topic != Topic::kFrameDelivered) return false;
  const auto& frame = std::get<StepFrame>(received.message);
  if (frame.receiver != receiver_) return false;
  const uint32_t first = frame.header.step;
  const auto fail = [&](uint32_t step, const std::string& what) {
    throw RunError(node_name_of_id(receiver_) + ": step " + std::to_string(step) + ": " + what);
  };
  if (frame.steps == 0) fail(first, "a delivered frame that covers no step");
  if (frame.steps > kPlantBatch)
    fail(first, "a delivered frame that covers " + std::to_string(frame.steps) + " steps (at most " +
                    std::to_string(kPlantBatch) + ")");
  const uint64_t end = uint64_t{first} + frame.steps;
  for (uint64_t s = first; s < end; ++s)
    if (frames_.contains(static_cast<uint32_t>(s)))
      fail(static_cast<uint32_t>(s), "a second delivered frame arrived for the same step");
  if (frame.steps == 1) {
    frames_.emplace(first, frame);
    return true;
  }
  const auto check = [&](const auto& samples) {
    for (const auto& sample : samples)
      if (const uint32_t d = sample.header.delivery_step; d < first || d >= end)
        fail(first, "a sample for delivery step " + std::to_string(d) + " in a frame that covers steps " +
                        std::to_string(first) + ".." + std::to_string(end - 1));
  };
  check(frame.measurements);
  check(frame.messages);
  check(frame.actuations);
  for (uint64_t s = first; s < end; ++s) frames_[static_cast<uint32_t>(s)].header.step = static_cast<uint32_t>(s);
  const auto file = [&](const auto& samples, auto member) {
    for (const auto& sample : samples) (frames_[sample.header.delivery_step].*member).push_back(sample);
  };
  file(frame.measurements, &StepFrame::measurements);
  file(frame.messages, &StepFrame::messages);
  file(frame.actuations, &StepFrame::actuations);
  return true;
}

DeliveryCollector::StepSet DeliveryCollector::take(uint32_t step) {
  StepSet set;
  if (auto it = frames_.find(step); it != frames_.end()) {
    set.measurements = std::move(it->second.measurements);
    set.messages = std::move(it->second.messages);
    set.actuations = std::move(it->second.actuations);
    frames_.erase(it);
  }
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
                         std::chrono::milliseconds step_timeout, int middleboxes)
    : transport_(transport),
      agent_count_(agent_count),
      step_size_(step_size),
      steps_(steps),
      step_timeout_(step_timeout) {
  for (int32_t id : process_ids(ProcessLayout(agent_count_, ProcessOptions{1, middleboxes}))) {
    seen_[id] = Seen{};
    waiting_ready_[id] = true;
  }
}

void Coordinator::on_receive(const Received& received, const ProgressFn& progress) {
  if (received.topic == Topic::kReady) {
    waiting_ready_.erase(std::get<Ready>(received.message).header.sender);
    return;
  }
  if (received.topic != Topic::kProgress) return;
  const auto& report = std::get<resbed::Progress>(received.message);
  auto it = seen_.find(report.header.sender);
  if (it == seen_.end()) return;
  const auto now = std::chrono::steady_clock::now();
  it->second.completed = std::max(it->second.completed, report.header.step);
  it->second.waiting = report.waiting;
  it->second.heard = now;
  deadline_misses_ = std::max(deadline_misses_, report.deadline_misses);
  uint32_t least = steps_;
  for (const auto& [id, seen] : seen_) least = std::min(least, seen.completed);
  if (least != completed_) {
    completed_ = least;
    advanced_ = now;
    if (progress && completed_ > 0)
      progress(Progress{completed_ - 1, steps_, (completed_ - 1) * step_size_, deadline_misses_});
  }
}

uint32_t Coordinator::completed_by(int32_t id) const {
  const auto it = seen_.find(id);
  return it == seen_.end() ? 0 : it->second.completed;
}

void Coordinator::start() {
  if (started_) return;
  started_ = true;
  const auto now = std::chrono::steady_clock::now();
  advanced_ = now;
  for (auto& [id, seen] : seen_) seen.heard = now;
  StepCommand command;
  command.header = make_header(0, step_size_, node_id::kCoordinator, 0);
  transport_.write(Topic::kControl, command);
}

std::string Coordinator::stall_message(std::chrono::steady_clock::time_point now, const std::string& why) const {
  const uint32_t k = completed_;
  std::string silent, stuck;
  for (const auto& [id, seen] : seen_) {
    if (seen.completed == steps_) continue;
    if (now - seen.heard >= step_timeout_ / 2) silent += (silent.empty() ? "" : ", ") + node_name_of_id(id);
    if (seen.completed == k)
      stuck += (stuck.empty() ? "" : ", ") + node_name_of_id(id) +
               (seen.waiting.empty() ? std::string() : " (waiting for " + seen.waiting + ")");
  }
  std::ostringstream os;
  os << "step " << k << " (t = " << k * step_size_ << " s) " << why << ": ";
  if (!silent.empty())
    os << "no acknowledgement from " << silent;
  else
    os << "no progress from " << stuck;
  return os.str();
}

void Coordinator::check_stall(std::chrono::steady_clock::time_point now) const {
  if (!started_ || done() || now - advanced_ < step_timeout_) return;
  std::ostringstream why;
  why << "did not complete within " << step_timeout_.count() / 1000.0 << " s";
  throw RunError(stall_message(now, why.str()));
}

void Coordinator::wait_ready(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!all_ready()) {
    std::optional<Received> received = transport_.inbox().pop_until(deadline);
    if (!received) {
      if (transport_.inbox().closed()) throw StopRequested{};
      std::string names;
      for (const auto& [id, waiting] : waiting_ready_) names += (names.empty() ? "" : ", ") + node_name_of_id(id);
      throw RunError("discovery barrier timed out: never ready: " + names);
    }
    on_receive(*received, nullptr);
  }
}

uint32_t Coordinator::run(const ProgressFn& progress) {
  start();
  // Wake at least every progress interval to look for a stall, and look
  // after every message too: the live processes' heartbeats (one per
  // progress interval each) arrive more often than the poll expires, so a
  // stall check only on an empty inbox would never run while one process
  // is silent and the others keep reporting that they wait for it.
  const auto poll = progress_interval(step_timeout_);
  while (!done()) {
    std::optional<Received> received = transport_.inbox().pop_until(std::chrono::steady_clock::now() + poll);
    if (received) {
      on_receive(*received, progress);
    } else if (transport_.inbox().closed()) {
      throw StopRequested{};
    }
    check_stall(std::chrono::steady_clock::now());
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
