/// @file reference_kinds.hpp
/// The generic reference agent kinds of agents/ (registered by chapters/all.cpp).
#pragma once

namespace resbed {

class Registry;

/// Agent kind `luenberger` (agents/luenberger/luenberger_estimator.hpp), the
/// default kind of an agent without `algorithm:`.
void register_luenberger(Registry& registry);

/// Agent kind `local_luenberger` (agents/local_luenberger/local_luenberger_estimator.hpp):
/// each agent estimates its own block of the state from its neighbours' estimates.
void register_local_luenberger(Registry& registry);

}  // namespace resbed
