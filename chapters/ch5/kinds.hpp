/// @file kinds.hpp
/// Chapter 5's kinds, one registration function per kind (ch5_kinds.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch5 {
/// Plant kind `robot_arm` (5.4).
void register_robot_arm(Registry& registry);
/// Agent kind `secure_kfilter` (secure_kfilter_agent.hpp).
void register_secure_kfilter(Registry& registry);
/// Design kind `kfilter_constants` ((5.14), (5.24), (5.25)).
void register_kfilter_constants(Registry& registry);
}  // namespace ch5
}  // namespace resbed
