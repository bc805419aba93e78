/// @file link.hpp
/// The links of a run: every sample between two processes crosses the
/// attacker middlebox on exactly one of these.
#pragma once

#include <compare>
#include <string>

namespace resbed {

/// Kinds of link (one per direction and pair).
enum class LinkKind { kMeasurement, kEstimate, kActuation };

/// A directed link through the attacker middlebox. Node ids as in
/// messages.hpp (plant = 0, agents 1..N). For measurement links
/// from = plant, to = agent; for actuation links from = agent, to = plant,
/// channel = input channel; for estimate links channel = -1.
struct LinkId {
  LinkKind kind = LinkKind::kEstimate;
  int from = 0;
  int to = 0;
  int channel = -1;  ///< actuation links: plant input channel; else -1
  auto operator<=>(const LinkId&) const = default;
};

/// Canonical selector text of one link: "measurement:plant->3",
/// "estimate:1->2", "actuation:2->plant#0" (accepted back by the loader).
std::string to_string(const LinkId& link);

}  // namespace resbed
