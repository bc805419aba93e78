/// @file kinds.hpp
/// Chapter 4's kinds, one registration function per kind.
#pragma once

namespace resbed {
class Registry;
namespace ch4 {
/// Agent kind `event_resilient` (event_resilient_kind.cpp).
void register_event_resilient(Registry& registry);
/// Design kind `event_resilient` (event_resilient_design_kind.cpp).
void register_event_resilient_design(Registry& registry);
}  // namespace ch4
}  // namespace resbed
