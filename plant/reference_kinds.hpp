/// @file reference_kinds.hpp
/// The generic reference plant kinds of plant/ (registered by chapters/all.cpp).
#pragma once

namespace resbed {

class Registry;

/// Plant kind `linear_exosystem` (plant/linear_exosystem/linear_exosystem_spec.hpp).
void register_linear_exosystem(Registry& registry);
/// Plant kind `fmu` (plant/fmu/fmu_spec.hpp).
void register_fmu(Registry& registry);

}  // namespace resbed
