// resbed-plant: integrates the physical system and publishes its sensors.
#include "plant/plant_node.hpp"
#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::node_main(argc, argv, resbed::Role::kPlant,
                           [](const resbed::NodeContext& context, int) { return resbed::make_plant_node(context); });
}
