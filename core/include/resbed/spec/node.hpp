/// @file node.hpp
/// The scenario loader's YAML document tree where every node remembers
/// where it came from (file, 1-based line), so that values merged from
/// agent_defaults or injected by --set overrides are still reported at their
/// origin. Built from yaml-cpp's parser events (yaml-cpp stays private to
/// resbed_core), within the limits of limits.hpp: at most limits::kNodes
/// nodes after alias expansion, nesting at most limits::kDepth, no alias
/// inside its own anchor.
#pragma once

#include <string>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/spec/limits.hpp"

namespace resbed::spec {

struct Node {
  enum class Kind { kNull, kScalar, kSeq, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;            ///< kScalar: the text
  bool quoted = false;           ///< kScalar: written quoted ('..', "..", |, >) or tagged '!'
  std::string tag;               ///< an explicit tag as written ("!!str", "!custom"); "" if none
  std::vector<Node> items;       ///< kSeq
  std::vector<std::string> keys; ///< kMap: keys, in document order
  std::vector<Node> values;      ///< kMap: values, parallel to keys
  std::string file;              ///< origin file ("--set" for overrides)
  int line = 1;                  ///< 1-based; a map value carries its key's line

  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_seq() const { return kind == Kind::kSeq; }
  bool is_map() const { return kind == Kind::kMap; }
  /// A plain scalar: neither quoted nor tagged (what numbers, integers and bools must be).
  bool is_plain_scalar() const { return kind == Kind::kScalar && !quoted && tag.empty(); }
  const Node* find(const std::string& key) const;
  Node* find(const std::string& key);
  /// Short description for error messages: "'abc'", "a list", "a map",
  /// "nothing"; a scalar is quoted with printable().
  std::string describe() const;
};

/// `text` made safe to quote in a message: control characters, invalid
/// UTF-8 and NUL bytes escaped (\n, \t, \0, \xNN), at most `max_bytes` bytes
/// of the value (then "..." and the total size).
std::string printable(const std::string& text, std::size_t max_bytes = limits::kQuotedBytes);

/// Strict UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool valid_utf8(const std::string& text);

/// Why an input file cannot be read (read_input_file).
class InputFileError : public Error {
 public:
  enum class Problem { kMissing, kDirectory, kNotRegular, kTooLarge, kUnreadable };
  InputFileError(Problem problem, std::string detail)
      : Error(detail), problem_(problem), detail_(std::move(detail)) {}
  Problem problem() const { return problem_; }
  /// "is a directory", "is not a regular file (a FIFO)", "has 17825792 bytes,
  /// more than the limit of 16777216", "does not exist", "cannot be read: ...".
  const std::string& detail() const { return detail_; }

 private:
  Problem problem_;
  std::string detail_;
};

/// Reads an input file: a regular file of at most limits::kFileBytes. A
/// directory, FIFO, socket or device is rejected from its stat() before it
/// is opened (and opened with O_NONBLOCK and fstat()ed again), so it can
/// neither block nor be read without bound. Throws InputFileError.
std::string read_input_file(const std::string& path);

/// The reason a path written in a scenario (extends:, gains_file:) is
/// unusable before any file system call ("path contains a NUL byte", "path
/// too long (N bytes, at most 4096)", "file name too long (N bytes, at most
/// 255)"), or "" if it is fine.
std::string path_problem(const std::string& path);

/// Parses YAML text. Syntax errors, duplicate keys, non-scalar keys and the
/// limits (nodes, depth, self-referencing aliases) throw
/// ScenarioError(file, line, key, ...).
Node parse_yaml(const std::string& text, const std::string& file, int line_offset = 0);

/// Reads (read_input_file) and parses a file; a file that cannot be read is
/// ScenarioError(path, 0, "file", ...).
Node parse_yaml_file(const std::string& path);

/// Applies one "key.path[2].x=value" override to `root` (creating map keys
/// as needed; a list index may equal the list size to append). Errors throw
/// ScenarioError("--set", 1, key, ...).
void apply_override(Node& root, const std::string& override_text);

/// Deep merge: keys of `over` win; maps are merged recursively, anything else
/// (lists included) is replaced as a whole.
Node deep_merge(const Node& base, const Node& over);

}  // namespace resbed::spec
