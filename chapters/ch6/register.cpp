// Chapter 6's kinds: none yet (docs/architecture.md shows how to add one).
#include "chapters/ch6/register.hpp"

namespace resbed::ch6 {

void register_kinds(Registry&) {}

}  // namespace resbed::ch6
