/// @file register.cpp
#include "python/register.hpp"

namespace resbed {

void register_python_kinds(Registry& registry) {
  register_python_agent(registry);
  register_python_attack(registry);
}

}  // namespace resbed
