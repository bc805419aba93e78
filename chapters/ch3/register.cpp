// Chapter 3's kinds: the multi-disturbance plant (3.1)-(3.5), the three-stage
// estimator and the H-infinity baseline, their LMI designs, and the summary section.
#include "chapters/ch3/register.hpp"

#include "chapters/ch3/kinds.hpp"

namespace resbed::ch3 {

void register_kinds(Registry& registry) {
  register_plant(registry);
  register_agents(registry);
  register_designs(registry);
  register_summary(registry);
}

}  // namespace resbed::ch3
