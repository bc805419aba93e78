#include "resbed/process_layout.hpp"

#include <algorithm>

#include "resbed/errors.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed {

void process_option_fields(spec::Archive& a, ProcessOptions& o) {
  a.visit("agents_per_process", o.agents_per_process,
          spec::field("agents hosted by one agent process (one DDS participant); 1: a process per agent")
              .in_range(1, 4096));
  a.visit("middleboxes", o.middleboxes,
          spec::field("middlebox processes, each owning the receivers of index m - 1 modulo M (docs/hosts.md)")
              .in_range(1, kMaxMiddleboxes));
  static const spec::Choices<DiscoveryMode> kDiscoveryModes{
      "discovery mode", {{"star", DiscoveryMode::kStar}, {"mesh", DiscoveryMode::kMesh}}};
  a.visit("discovery", o.discovery, kDiscoveryModes,
          spec::field("whom the processes discover: star (the coordinator and the middleboxes only; "
                      "discovery grows with N, not N^2) or mesh (everyone everyone: the DDS default); "
                      "changes no result (docs/hosts.md \"Discovery\")"));
}

ProcessLayout::ProcessLayout(int agent_count, const ProcessOptions& options)
    : agent_count_(agent_count), per_process_(options.agents_per_process), middleboxes_(options.middleboxes),
      discovery_(options.discovery) {
  if (per_process_ < 1) throw Error("agents_per_process must be at least 1, got " + std::to_string(per_process_));
  if (middleboxes_ < 1 || middleboxes_ > kMaxMiddleboxes)
    throw Error("middleboxes must be in 1.." + std::to_string(kMaxMiddleboxes) + ", got " + std::to_string(middleboxes_));
}

int ProcessLayout::middlebox_of(int32_t receiver) const {
  if (receiver != node_id::kPlant && (receiver < 1 || receiver > agent_count_))
    throw Error("no middlebox owns " + std::to_string(receiver) + ": not the plant or an agent of the run");
  const int index = receiver == node_id::kPlant ? 0 : receiver;
  return index % middleboxes_ + 1;
}

std::string ProcessLayout::middlebox_name(int m) { return m == 1 ? "attacker" : "attacker-" + std::to_string(m); }

int ProcessLayout::agent_processes() const { return (agent_count_ + per_process_ - 1) / per_process_; }

int ProcessLayout::group_of(int agent_id) const {
  if (agent_id < 1 || agent_id > agent_count_)
    throw Error("agent " + std::to_string(agent_id) + " is not in the run (1.." + std::to_string(agent_count_) + ")");
  return (agent_id - 1) / per_process_ + 1;
}

std::vector<int> ProcessLayout::agents_of(int group) const {
  if (group < 1 || group > agent_processes())
    throw Error("agent process group " + std::to_string(group) + " is not in the run (1.." +
                std::to_string(agent_processes()) + ")");
  std::vector<int> ids;
  for (int id = (group - 1) * per_process_ + 1; id <= std::min(group * per_process_, agent_count_); ++id)
    ids.push_back(id);
  return ids;
}

std::string ProcessLayout::group_name(int group) const {
  const std::vector<int> ids = agents_of(group);
  if (per_process_ == 1) return "agent-" + std::to_string(ids.front());
  return "agents-" + std::to_string(ids.front()) + "-" + std::to_string(ids.back());
}

std::string ProcessLayout::process_of_agent(int agent_id) const { return group_name(group_of(agent_id)); }

std::vector<std::string> ProcessLayout::process_names() const {
  std::vector<std::string> names{"plant"};
  for (int m = 1; m <= middleboxes_; ++m) names.push_back(middlebox_name(m));
  for (int g = 1; g <= agent_processes(); ++g) names.push_back(group_name(g));
  return names;
}

}  // namespace resbed
