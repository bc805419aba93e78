// resbed-agent: one distributed estimator, started with the scenario and its
// id, or a group of them in one process (--group, deployment.agents_per_process).
#include "agents/agent_group_node.hpp"
#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::node_main(argc, argv, resbed::Role::kAgent, [](const resbed::NodeContext& context, int group) {
    return resbed::make_agent_group_node(context, group);
  });
}
