/// @file register.hpp
/// The Python kinds (registered by chapters/all.cpp with the reference kinds).
#pragma once

namespace resbed {

class Registry;

/// Agent kind `python` (python_agent.hpp).
void register_python_agent(Registry& registry);

/// Attack kind `python` (python_attack.hpp).
void register_python_attack(Registry& registry);

/// Every Python kind.
void register_python_kinds(Registry& registry);

}  // namespace resbed
