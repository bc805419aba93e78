// resbed-attacker: the middlebox process on every link (or, split, on a share of them: --middlebox).
#include "attacker/attacker_node.hpp"
#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::node_main(argc, argv, resbed::Role::kAttacker,
                           [](const resbed::NodeContext& context, int middlebox) {
                             return resbed::make_attacker_node(context, middlebox);
                           });
}
