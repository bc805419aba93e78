// resbed-agent: one distributed estimator, started with the scenario and its id.
#include "agents/agent_node.hpp"
#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::node_main(argc, argv, resbed::Role::kAgent, [](const resbed::NodeContext& context, int id) {
    return resbed::make_agent_node(context, id);
  });
}
