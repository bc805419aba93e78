// Chapter 5's kinds: none yet (docs/architecture.md shows how to add one).
#include "chapters/ch5/register.hpp"

namespace resbed::ch5 {

void register_kinds(Registry&) {}

}  // namespace resbed::ch5
