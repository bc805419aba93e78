/// @file design_kinds.hpp
/// Chapter 1's design kinds (luenberger_design_kind.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch1 {
/// `luenberger_decay` and `luenberger_hinf`.
void register_luenberger_designs(Registry& registry);
}  // namespace ch1
}  // namespace resbed
