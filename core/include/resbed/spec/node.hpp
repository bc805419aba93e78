/// @file node.hpp
/// The scenario loader's YAML document tree where every node remembers
/// where it came from (file, 1-based line), so that values merged from
/// agent_defaults or injected by --set overrides are still reported at their
/// origin. Built from yaml-cpp (which stays private to resbed_core).
#pragma once

#include <string>
#include <vector>

namespace resbed::spec {

struct Node {
  enum class Kind { kNull, kScalar, kSeq, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;            ///< kScalar: the text
  bool quoted = false;           ///< kScalar: written quoted ('..', "..", |, >)
  std::vector<Node> items;       ///< kSeq
  std::vector<std::string> keys; ///< kMap: keys, in document order
  std::vector<Node> values;      ///< kMap: values, parallel to keys
  std::string file;              ///< origin file ("--set" for overrides)
  int line = 1;                  ///< 1-based; a map value carries its key's line

  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_seq() const { return kind == Kind::kSeq; }
  bool is_map() const { return kind == Kind::kMap; }
  const Node* find(const std::string& key) const;
  Node* find(const std::string& key);
  /// Short description for error messages: "'abc'", "a list", "a map", "nothing".
  std::string describe() const;
};

/// Parses YAML text. Syntax errors, duplicate keys and non-scalar keys throw
/// ScenarioError(file, line, "yaml", ...). Comments are dropped.
Node parse_yaml(const std::string& text, const std::string& file, int line_offset = 0);

/// Reads and parses a file (ScenarioError(path, 0, "file", ...) if unreadable).
Node parse_yaml_file(const std::string& path);

/// Applies one "key.path[2].x=value" override to `root` (creating map keys
/// as needed; a list index may equal the list size to append). Errors throw
/// ScenarioError("--set", 1, key, ...).
void apply_override(Node& root, const std::string& override_text);

/// Deep merge: keys of `over` win; maps are merged recursively, anything else
/// (lists included) is replaced as a whole.
Node deep_merge(const Node& base, const Node& over);

}  // namespace resbed::spec
