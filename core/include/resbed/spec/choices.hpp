/// @file choices.hpp
/// The table of an enum's scenario names: the one place where a mode that a
/// scenario writes as a word ("adaptive", "periodic") meets the enum the code
/// switches on. Field lists read and write such a mode through its table
/// (archive.hpp), so no spec holds the word and no code compares it.
///
///   inline const spec::Choices<Trigger> kTriggers{"trigger", {{"event", Trigger::kEvent},
///                                                            {"periodic", Trigger::kPeriodic}}};
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "resbed/errors.hpp"

namespace resbed::spec {

template <class E>
struct Choices {
  std::string what;                              ///< what the mode is, for messages: "unknown <what> 'x'"
  std::vector<std::pair<std::string, E>> table;  ///< name -> value, in the order messages list them

  /// The name of `value`. @throws resbed::Error for a value the table lacks.
  const std::string& name(E value) const {
    for (const auto& [n, v] : table)
      if (v == value) return n;
    throw Error("no name for this " + what + " (enum value " + std::to_string(static_cast<long long>(value)) + ")");
  }
  /// The value named `name`, or nullptr.
  const E* find(const std::string& name) const {
    for (const auto& [n, v] : table)
      if (n == name) return &v;
    return nullptr;
  }
  /// The value named `name`. @throws resbed::Error for an unknown name.
  E value(const std::string& name) const {
    if (const E* v = find(name)) return *v;
    throw Error("unknown " + what + " '" + name + "'");
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : table) out.push_back(entry.first);
    return out;
  }
};

}  // namespace resbed::spec
