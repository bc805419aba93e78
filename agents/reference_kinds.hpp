/// @file reference_kinds.hpp
/// The generic reference agent kinds of agents/ (registered by chapters/all.cpp).
#pragma once

namespace resbed {

class Registry;

/// Agent kind `luenberger` (agents/luenberger/luenberger_estimator.hpp), the
/// default kind of an agent without `algorithm:`.
void register_luenberger(Registry& registry);

}  // namespace resbed
