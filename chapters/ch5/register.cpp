// Chapter 5's kinds: the robot arm plant, the secure K-filter agent, the
// K-filter constants design, and the chapter's summary section.
#include "chapters/ch5/register.hpp"

#include "chapters/ch5/ch5_summary.hpp"
#include "chapters/ch5/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch5 {

void register_kinds(Registry& registry) {
  register_robot_arm(registry);
  register_secure_kfilter(registry);
  register_kfilter_constants(registry);
  registry.add_summary_section({"ch5", add_ch5_summary});
}

}  // namespace resbed::ch5
