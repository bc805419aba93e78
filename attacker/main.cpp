// resbed-attacker: the middlebox process on every link.
#include "attacker/attacker_node.hpp"

int main(int argc, char** argv) {
  return resbed::node_main(argc, argv, resbed::Role::kAttacker,
                           [](const resbed::NodeContext& context, int) { return resbed::make_attacker_node(context); });
}
