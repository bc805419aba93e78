/// @file all.hpp
/// Registers every kind resbed knows: the generic reference kinds of plant/
/// and agents/, then each chapter's (docs/architecture.md).
#pragma once

namespace resbed {

class Registry;

namespace chapters {

/// Fills `registry` (once; later calls do nothing for the same registry).
void register_all(Registry& registry);
/// register_all(registry()): what every main calls first.
void register_all();

}  // namespace chapters
}  // namespace resbed
