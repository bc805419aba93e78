/// @file reader.hpp
/// The loader framework's readers: typed access to a scenario tree (node.hpp)
/// that turns every problem into ScenarioError(file, line, key.path, reason)
/// naming the offending node. The generic parts of the loader read with
/// these; plant, agent and design kinds read their sections with their field
/// lists (spec/archive.hpp), whose ReadArchive uses the same functions, so
/// every part reports errors the same way. The format is documented in
/// docs/scenarios.md.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "resbed/integrator_spec.hpp"
#include "resbed/spec/node.hpp"

namespace resbed::spec {

/// Throws ScenarioError at node `n`, key path `path` ("(root)" if empty).
[[noreturn]] void fail(const Node& n, const std::string& path, const std::string& reason);

/// "a.b" from ("a", "b"); "b" from ("", "b").
std::string child(const std::string& path, const std::string& key);
/// "a[3]".
std::string index(const std::string& path, std::size_t i);
/// "3x2".
std::string shape(Eigen::Index rows, Eigen::Index cols);
/// Shortest round-trip text of a double (std::to_chars).
std::string fmt(double v);

/// Reads one YAML map: rejects unknown keys up front (so a typo is reported
/// as such, with a suggestion, rather than as the missing key it was meant
/// to be). A null node reads as an empty map.
class MapReader {
 public:
  MapReader(const Node& n, std::string path, std::vector<std::string> allowed);

  const Node* opt(const std::string& key) const;
  /// @throws ScenarioError "missing required key 'key'" at this map.
  const Node& req(const std::string& key) const;
  bool has(const std::string& key) const { return opt(key) != nullptr; }
  /// The key path of `key` in this map.
  std::string path(const std::string& key) const { return child(path_, key); }
  const std::string& path() const { return path_; }
  const Node& node() const { return node_; }
  /// Throws ScenarioError at `key` if present, else at this map.
  [[noreturn]] void fail_at(const std::string& key, const std::string& reason) const;

  // Optional values of the generic parts (kinds read theirs with a field
  // list, spec/archive.hpp): the value of `key` if present, else `fallback`.
  /// An integer in [lo, hi].
  long long integer_in(const std::string& key, long long lo, long long hi, long long fallback) const;
  /// One of `choices` (a non-empty string); the message lists them.
  std::string choice_or(const std::string& key, const std::vector<std::string>& choices,
                        const std::string& fallback, const std::string& what) const;
  /// A vector of `size` entries (one number: all equal); absent: zeros.
  Eigen::VectorXd vector_or_zero(const std::string& key, Eigen::Index size, const std::string& what) const;

 private:
  const Node& node_;
  std::string path_;
  std::vector<std::string> allowed_;
};

/// A plain (unquoted, untagged) finite number.
double number(const Node& n, const std::string& path);
long long integer(const Node& n, const std::string& path);
uint64_t unsigned64(const Node& n, const std::string& path);
bool boolean(const Node& n, const std::string& path);
/// A string: any scalar (untagged, quoted or !!str) of at most
/// limits::kStringBytes bytes of valid UTF-8.
std::string text(const Node& n, const std::string& path);
std::string nonempty_text(const Node& n, const std::string& path);
/// A name: 1 to limits::kNameBytes bytes of [A-Za-z0-9_.-] (written to
/// file names and JSON, so never anything else).
std::string identifier(const Node& n, const std::string& path);
/// Throws at `n` unless `s` is a name (as identifier()).
void require_identifier(const std::string& s, const Node& n, const std::string& path);
/// Throws unless a rows x cols matrix is within limits::kMatrixEntries and
/// limits::kMatrixDimension (checked before anything is allocated).
void check_matrix_size(const Node& n, const std::string& path, long long rows, long long cols);
double positive(const Node& n, const std::string& path);
double non_negative(const Node& n, const std::string& path);
/// The node as a list (null: an empty list if `null_is_empty`).
const Node& seq(const Node& n, const std::string& path, bool null_is_empty = false);

/// Element node and key path of entry (i, j) of a matrix written as rows.
struct MatrixNode {
  const Node& node;
  std::string path;
  bool rows_form;
  const Node& at(Eigen::Index i, Eigen::Index j) const;
  std::string path_at(Eigen::Index i, Eigen::Index j) const;
  const Node& row(Eigen::Index i) const;
  std::string path_row(Eigen::Index i) const;
};

/// A matrix: list of rows, or {eye: n[, scale: s]}, {zeros: n | [r, c]}, {diag: [..]}.
Eigen::MatrixXd matrix(const Node& n, const std::string& path);
/// A matrix of shape rows x cols (< 0: free); `what` names the shape.
Eigen::MatrixXd matrix(const Node& n, const std::string& path, Eigen::Index rows, Eigen::Index cols,
                       const std::string& what);
/// A vector: list of numbers, or one number meaning "all entries equal"
/// (only where the size is known, size >= 0).
Eigen::VectorXd vector(const Node& n, const std::string& path, Eigen::Index size, const std::string& what);
/// [start, end] with 0 <= start < end.
std::pair<double, double> interval(const Node& n, const std::string& path);
/// Sorted, non-overlapping list of intervals (touching allowed).
std::vector<std::pair<double, double>> interval_list(const Node& n, const std::string& path);
/// Checks that a muparser expression of t parses and evaluates.
void check_expression(const Node& n, const std::string& path, const std::string& expr);
/// `integrator: {rtol, atol, max_internal_step, max_num_steps}` into `spec`.
void parse_integrator(const Node& n, const std::string& path, IntegratorSpec& spec);

/// Levenshtein distance (suggestions for misspelt keys and kinds).
std::size_t edit_distance(const std::string& a, const std::string& b);
/// " (did you mean 'x'?)" for the closest of `candidates`, or "".
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c".
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace resbed::spec
