/// @file register.hpp
/// The kinds of chapter 5 (registered by chapters/all.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch5 {
void register_kinds(Registry& registry);
}  // namespace ch5
}  // namespace resbed
