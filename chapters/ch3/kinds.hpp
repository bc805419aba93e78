/// @file kinds.hpp
/// Chapter 3's kinds, one registration function per file.
#pragma once

namespace resbed {
class Registry;
namespace ch3 {
/// Plant kind `ch3_multi_disturbance` (ch3_plant_kind.cpp).
void register_plant(Registry& registry);
/// Agent kinds `three_stage` and `hinf_baseline` (ch3_agent_kinds.cpp).
void register_agents(Registry& registry);
/// Design kinds `ch3_three_stage` and `ch3_hinf_baseline` (ch3_design_kind.cpp).
void register_designs(Registry& registry);
/// Summary section `ch3` (ch3_summary.cpp).
void register_summary(Registry& registry);
}  // namespace ch3
}  // namespace resbed
