#include "resbed/discovery_plan.hpp"

#include "resbed/errors.hpp"
#include "resbed/participant_budget.hpp"
#include "resbed/process_layout.hpp"

namespace resbed {

namespace {
constexpr const char* kCoordinator = "coordinator";

/// The coordinator, then ProcessLayout::process_names(): plant, middleboxes, agent processes.
std::vector<std::string> participants_in_index_order(const ProcessLayout& layout) {
  std::vector<std::string> names{kCoordinator};
  for (std::string& name : layout.process_names()) names.push_back(std::move(name));
  return names;
}

/// The index of `participant` among `names` (participants_in_index_order()).
int index_in(const std::vector<std::string>& names, const ProcessLayout& layout, const std::string& participant) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == participant) return kParticipantIndexHeadroom + static_cast<int>(k);
  throw Error("'" + participant + "' is not a DDS participant of the run (coordinator, plant, attacker.., " +
              layout.group_name(1) + "..)");
}
}  // namespace

bool is_discovery_hub(const std::string& participant) {
  return participant == kCoordinator || participant == "attacker" || participant.rfind("attacker-", 0) == 0;
}

int run_participant_index(const ProcessLayout& layout, const std::string& participant) {
  return index_in(participants_in_index_order(layout), layout, participant);
}

DiscoveryPlan discovery_plan(const ProcessLayout& layout, const std::string& participant, int participant_index_limit) {
  const std::vector<std::string> names = participants_in_index_order(layout);
  const int own = index_in(names, layout, participant);  // checks the name in either mode
  if (layout.discovery() == DiscoveryMode::kMesh) return DiscoveryPlan{};
  DiscoveryPlan plan;
  plan.participant_index = own;
  plan.multicast = false;
  if (is_discovery_hub(participant)) {  // every index: it finds every leaf
    plan.hub = true;
    return plan;
  }
  plan.announce_to.push_back(index_in(names, layout, kCoordinator));
  for (int m = 1; m <= layout.middleboxes(); ++m)
    plan.announce_to.push_back(index_in(names, layout, ProcessLayout::middlebox_name(m)));
  // The indices no run participant has: where an outsider or a tool takes
  // the first free one. Announcing there too, a leaf finds an outsider that
  // started before it as soon as it starts itself (not only at the
  // outsider's next periodic announcement, 30 s with Cyclone).
  const int after_run = kParticipantIndexHeadroom + static_cast<int>(names.size());
  for (int i = 0; i < kParticipantIndexHeadroom; ++i) plan.announce_to.push_back(i);
  for (int i = after_run; i < participant_index_limit; ++i) plan.announce_to.push_back(i);
  return plan;
}

}  // namespace resbed
