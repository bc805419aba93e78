// Chapter 1's kinds: the LMI designs of the distributed Luenberger estimator
// (1.3), whose agent kind is a generic reference part (agents/luenberger).
#include "chapters/ch1/register.hpp"

#include "chapters/ch1/design_kinds.hpp"

namespace resbed::ch1 {

void register_kinds(Registry& registry) { register_luenberger_designs(registry); }

}  // namespace resbed::ch1
