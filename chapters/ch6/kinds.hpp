/// @file kinds.hpp
/// Chapter 6's kinds, one registration function per file.
#pragma once

namespace resbed {
class Registry;
namespace ch6 {
/// Plant kind `double_pendulum_group` (ch6_plant_kind.cpp).
void register_double_pendulum_group(Registry& registry);
/// Agent kinds `containment_nussbaum` and `containment_leader` (ch6_agent_kinds.cpp).
void register_containment_agents(Registry& registry);
/// Summary section `ch6` (ch6_summary.cpp).
void register_ch6_summary(Registry& registry);
}  // namespace ch6
}  // namespace resbed
