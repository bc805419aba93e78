// Chapter 4's kinds: the event-based resilient estimator and Theorem 4.5.1's design.
#include "chapters/ch4/register.hpp"

#include "chapters/ch4/kinds.hpp"

namespace resbed::ch4 {

void register_kinds(Registry& registry) {
  register_event_resilient(registry);
  register_event_resilient_design(registry);
}

}  // namespace resbed::ch4
