/// @file register.hpp
/// The kinds of chapter 1 (registered by chapters/all.cpp): the LMI designs
/// of the distributed Luenberger estimator (1.3) that the flagship uses.
#pragma once

namespace resbed {
class Registry;
namespace ch1 {
void register_kinds(Registry& registry);
}  // namespace ch1
}  // namespace resbed
