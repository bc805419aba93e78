// resbed-attacker: the middlebox process on every link.
#include "attacker/attacker_node.hpp"
#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::node_main(argc, argv, resbed::Role::kAttacker,
                           [](const resbed::NodeContext& context, int) { return resbed::make_attacker_node(context); });
}
