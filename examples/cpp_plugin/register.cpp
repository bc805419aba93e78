/// @file register.cpp
/// The plugin's one entry point (resbed/plugin.hpp).
#include "example_kinds.hpp"
#include "resbed/plugin.hpp"
#include "resbed/registry.hpp"

namespace {
void register_example_kinds(resbed::Registry& registry) {
  resbed::example::register_median_consensus(registry);
  resbed::example::register_stealthy_ramp(registry);
}
}  // namespace

RESBED_PLUGIN("resbed_example_kinds", register_example_kinds)
