/// @file register.hpp
/// The kinds of chapter 4 (registered by chapters/all.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch4 {
void register_kinds(Registry& registry);
}  // namespace ch4
}  // namespace resbed
