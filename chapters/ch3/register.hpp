/// @file register.hpp
/// The kinds of chapter 3 (registered by chapters/all.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch3 {
void register_kinds(Registry& registry);
}  // namespace ch3
}  // namespace resbed
