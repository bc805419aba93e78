#include "resbed/run_permissions.hpp"

#include "resbed/lockstep.hpp"

namespace resbed {
namespace {

ParticipantGrant grant_of(Role role, int agent_id, int agent_count) {
  const Endpoints endpoints = endpoints_of(role, agent_id, agent_count);
  ParticipantGrant grant{node_name(role, agent_id), {}, {}};
  for (const TopicKey& topic : endpoints.writes) grant.publish.push_back(topic_name(topic));
  for (const TopicKey& topic : endpoints.reads) grant.subscribe.push_back(topic_name(topic));
  return grant;
}

}  // namespace

std::vector<ParticipantGrant> run_grants(int agent_count) {
  std::vector<ParticipantGrant> grants;
  grants.push_back(grant_of(Role::kCoordinator, 0, agent_count));
  grants.push_back(grant_of(Role::kPlant, 0, agent_count));
  grants.push_back(grant_of(Role::kAttacker, 0, agent_count));
  for (int i = 1; i <= agent_count; ++i) grants.push_back(grant_of(Role::kAgent, i, agent_count));
  return grants;
}

}  // namespace resbed
