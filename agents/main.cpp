// resbed-agent: one distributed estimator, started with the scenario and its id.
#include "agents/agent_node.hpp"

int main(int argc, char** argv) {
  return resbed::node_main(argc, argv, resbed::Role::kAgent, [](const resbed::NodeContext& context, int id) {
    return resbed::make_agent_node(context, id);
  });
}
