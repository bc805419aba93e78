/// @file plant_model_include.hpp
/// Includes resbed::PlantModel from wherever the tree keeps it: today
/// plant/plant_model.hpp, after the lead's refactor
/// core/include/resbed/plant_model.hpp (same API).
#pragma once

#if __has_include("resbed/plant_model.hpp")
#include "resbed/plant_model.hpp"
#else
#include "plant/plant_model.hpp"
#endif
