#include "resbed/run_permissions.hpp"

#include "resbed/lockstep.hpp"

namespace resbed {
namespace {

ParticipantGrant grant_of(const std::string& name, const Endpoints& endpoints) {
  ParticipantGrant grant{name, {}, {}};
  for (const TopicKey& topic : endpoints.writes) grant.publish.push_back(topic_name(topic));
  for (const TopicKey& topic : endpoints.reads) grant.subscribe.push_back(topic_name(topic));
  return grant;
}

}  // namespace

std::vector<ParticipantGrant> run_grants(int agent_count) { return run_grants(ProcessLayout(agent_count, {})); }

std::vector<ParticipantGrant> run_grants(const ProcessLayout& layout) {
  std::vector<ParticipantGrant> grants;
  grants.push_back(grant_of(node_name(Role::kCoordinator), endpoints_in(layout, Role::kCoordinator, 0)));
  grants.push_back(grant_of(node_name(Role::kPlant), endpoints_in(layout, Role::kPlant, 0)));
  for (int m = 1; m <= layout.middleboxes(); ++m)
    grants.push_back(grant_of(ProcessLayout::middlebox_name(m), endpoints_in(layout, Role::kAttacker, m)));
  for (int g = 1; g <= layout.agent_processes(); ++g)
    grants.push_back(grant_of(layout.group_name(g), endpoints_in(layout, Role::kAgent, g)));
  return grants;
}

}  // namespace resbed
