/// @file limits.hpp
/// The input limits of the scenario loader (docs/scenarios.md, "Limits"):
/// every input that could make loading take unbounded memory or time is
/// rejected with a ScenarioError naming the limit, before anything large is
/// allocated. The committed scenarios stay far below each one (the largest
/// file has about 700 YAML nodes, 10 kB, nesting 9, matrices 64x64).
#pragma once

#include <cstddef>

namespace resbed::spec::limits {

/// Bytes of one input file (scenario, extends: base, gains file) or --set value.
inline constexpr std::size_t kFileBytes = 16u << 20;
/// YAML nodes of one document after alias expansion (scalars, lists, maps, keys).
inline constexpr std::size_t kNodes = 100000;
/// Nesting depth of lists and maps (block and flow).
inline constexpr int kDepth = 64;
/// Files in one extends: chain (the scenario itself included).
inline constexpr std::size_t kExtendsChain = 16;
/// Entries of one matrix (also of the {eye}/{zeros}/{diag} shorthands), and rows or columns.
inline constexpr long long kMatrixEntries = 1000000;
inline constexpr long long kMatrixDimension = 4096;
/// Agents of a scenario (every agent is a process) and attacks.
inline constexpr long long kAgents = 256;
inline constexpr std::size_t kAttacks = 256;
/// Bytes of a string value; of a name (an identifier [A-Za-z0-9_.-]); of a link selector.
inline constexpr std::size_t kStringBytes = 4096;
inline constexpr std::size_t kNameBytes = 64;
inline constexpr std::size_t kSelectorBytes = 256;
/// Bytes of a path, and of one of its components (PATH_MAX, NAME_MAX on Linux).
inline constexpr std::size_t kPathBytes = 4096;
inline constexpr std::size_t kPathComponentBytes = 255;
/// Bytes of a value quoted in an error message.
inline constexpr std::size_t kQuotedBytes = 200;
/// lockstep timeouts [s]: (0, max].
inline constexpr double kStepTimeoutSeconds = 3600.0;
inline constexpr double kDiscoveryTimeoutSeconds = 600.0;

}  // namespace resbed::spec::limits
