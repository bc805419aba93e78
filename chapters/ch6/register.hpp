/// @file register.hpp
/// The kinds of chapter 6 (registered by chapters/all.cpp).
#pragma once

namespace resbed {
class Registry;
namespace ch6 {
void register_kinds(Registry& registry);
}  // namespace ch6
}  // namespace resbed
