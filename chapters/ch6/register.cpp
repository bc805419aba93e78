// Chapter 6's kinds: the double pendulum group, the containment followers and
// leaders, and the chapter-6 summary section.
#include "chapters/ch6/register.hpp"

#include "chapters/ch6/kinds.hpp"

namespace resbed::ch6 {

void register_kinds(Registry& registry) {
  register_double_pendulum_group(registry);
  register_containment_agents(registry);
  register_ch6_summary(registry);
}

}  // namespace resbed::ch6
