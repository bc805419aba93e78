/// @file reader.cpp
/// The loader framework's typed readers (reader.hpp).
#include "resbed/spec/reader.hpp"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "resbed/errors.hpp"
#include "resbed/spec/limits.hpp"

namespace resbed::spec {

void fail(const Node& n, const std::string& path, const std::string& reason) {
  throw ScenarioError(n.file, n.line, path.empty() ? "(root)" : path, reason);
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string shape(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "x" + std::to_string(c); }

std::string fmt(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t tmp = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = tmp;
    }
  }
  return d[b.size()];
}


std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 64) return "";  // no key is that long; and the distance is quadratic
  std::string best;
  size_t best_d = std::numeric_limits<size_t>::max();
  for (const auto& a : candidates) {
    const size_t d = edit_distance(word, a);
    if (d < best_d) best_d = d, best = a;
  }
  if (!best.empty() && best_d <= std::max<size_t>(2, word.size() / 3)) return " (did you mean '" + best + "'?)";
  return "";
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// ----------------------------------------------------------------- MapReader

MapReader::MapReader(const Node& n, std::string path, std::vector<std::string> allowed)
    : node_(n), path_(std::move(path)), allowed_(std::move(allowed)) {
  if (n.is_null()) return;  // an empty section reads as an empty map
  if (!n.is_map()) fail(n, path_, "expected a map, got " + n.describe());
  for (size_t i = 0; i < n.keys.size(); ++i) {
    const std::string& k = n.keys[i];
    if (std::find(allowed_.begin(), allowed_.end(), k) != allowed_.end()) continue;
    fail(n.values[i], child(path_, printable(k, 64)), "unknown key" + suggestion(k, allowed_) + "; allowed here: " + join(allowed_));
  }
}

const Node* MapReader::opt(const std::string& key) const { return node_.is_map() ? node_.find(key) : nullptr; }

const Node& MapReader::req(const std::string& key) const {
  const Node* v = opt(key);
  if (v == nullptr) fail(node_, child(path_, key), "missing required key '" + key + "'");
  return *v;
}

void MapReader::fail_at(const std::string& key, const std::string& reason) const {
  if (const Node* v = opt(key)) fail(*v, path(key), reason);
  fail(node_, path(key), reason);
}

long long MapReader::integer_in(const std::string& key, long long lo, long long hi, long long fallback) const {
  const Node* v = opt(key);
  if (v == nullptr) return fallback;
  const long long k = integer(*v, path(key));
  if (k < lo || k > hi)
    fail(*v, path(key), "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(k));
  return k;
}
std::string MapReader::choice_or(const std::string& key, const std::vector<std::string>& choices,
                                 const std::string& fallback, const std::string& what) const {
  const Node* v = opt(key);
  if (v == nullptr) return fallback;
  const std::string s = nonempty_text(*v, path(key));
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    fail(*v, path(key), "unknown " + what + " '" + printable(s) + "' (supported: " + join(choices) + ")");
  return s;
}
Eigen::VectorXd MapReader::vector_or_zero(const std::string& key, Eigen::Index size, const std::string& what) const {
  const Node* v = opt(key);
  return v ? spec::vector(*v, path(key), size, what) : Eigen::VectorXd(Eigen::VectorXd::Zero(size));
}
// ------------------------------------------------------------------ values

namespace {
/// A tagged scalar is never a number, an integer or a bool (`!!str 0.5` is a
/// string by its tag; any other tag is not ours to interpret).
void require_plain(const Node& n, const std::string& path, const char* what) {
  if (n.is_scalar() && !n.tag.empty())
    fail(n, path, std::string("expected a plain (untagged) ") + what + ", got " + n.describe());
}
}  // namespace

double number(const Node& n, const std::string& path) {
  require_plain(n, path, "number");
  if (!n.is_plain_scalar()) fail(n, path, "expected a number, got " + n.describe());
  std::string s = n.scalar;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (!s.empty() && res.ec == std::errc::result_out_of_range && res.ptr == s.data() + s.size())
    fail(n, path, "not a finite number: " + n.describe() + " is out of the range of a double");
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected a number, got " + n.describe());
  }
  if (!std::isfinite(v)) fail(n, path, "expected a finite number, got " + n.describe());
  return v;
}

long long integer(const Node& n, const std::string& path) {
  require_plain(n, path, "integer");
  if (!n.is_plain_scalar()) fail(n, path, "expected an integer, got " + n.describe());
  std::string s = n.scalar;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (!s.empty() && res.ec == std::errc::result_out_of_range && res.ptr == s.data() + s.size())
    fail(n, path, "integer out of range: " + n.describe() + " does not fit in 64 bits");
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected an integer, got " + n.describe());
  }
  return v;
}

uint64_t unsigned64(const Node& n, const std::string& path) {
  require_plain(n, path, "integer");
  if (!n.is_plain_scalar()) fail(n, path, "expected a non-negative integer, got " + n.describe());
  const std::string& s = n.scalar;
  uint64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected a non-negative integer (uint64), got " + n.describe());
  }
  return v;
}

bool boolean(const Node& n, const std::string& path) {
  require_plain(n, path, "bool");
  if (n.is_plain_scalar()) {
    if (n.scalar == "true" || n.scalar == "True" || n.scalar == "TRUE") return true;
    if (n.scalar == "false" || n.scalar == "False" || n.scalar == "FALSE") return false;
  }
  fail(n, path, "expected true or false, got " + n.describe());
}

std::string text(const Node& n, const std::string& path) {
  if (!n.is_scalar()) fail(n, path, "expected a string, got " + n.describe());
  if (!n.tag.empty() && n.tag != "!!str") fail(n, path, "expected a string, got " + n.describe());
  if (n.scalar.size() > limits::kStringBytes)
    fail(n, path, "string of " + std::to_string(n.scalar.size()) + " bytes, more than the limit of " +
                      std::to_string(limits::kStringBytes));
  if (!valid_utf8(n.scalar)) fail(n, path, "not valid UTF-8: " + n.describe());
  return n.scalar;
}

void require_identifier(const std::string& s, const Node& n, const std::string& path) {
  if (s.empty()) fail(n, path, "must not be empty");
  if (s.size() > limits::kNameBytes)
    fail(n, path, "a name of " + std::to_string(s.size()) + " bytes, more than the limit of " +
                      std::to_string(limits::kNameBytes));
  if (!valid_utf8(s)) fail(n, path, "not valid UTF-8: '" + printable(s) + "'");
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
      fail(n, path, "a name may hold only letters, digits, '_', '.' and '-', got '" + printable(s) + "'");
}

std::string identifier(const Node& n, const std::string& path) {
  if (!n.is_scalar()) fail(n, path, "expected a name, got " + n.describe());
  if (!n.tag.empty() && n.tag != "!!str") fail(n, path, "expected a name, got " + n.describe());
  require_identifier(n.scalar, n, path);
  return n.scalar;
}

std::string nonempty_text(const Node& n, const std::string& path) {
  std::string s = text(n, path);
  if (s.empty()) fail(n, path, "must not be empty");
  return s;
}

double positive(const Node& n, const std::string& path) {
  const double v = number(n, path);
  if (!(v > 0.0)) fail(n, path, "must be > 0, got " + fmt(v));
  return v;
}

double non_negative(const Node& n, const std::string& path) {
  const double v = number(n, path);
  if (v < 0.0) fail(n, path, "must be >= 0, got " + fmt(v));
  return v;
}

const Node& seq(const Node& n, const std::string& path, bool null_is_empty) {
  if (n.is_seq() || (null_is_empty && n.is_null())) return n;
  fail(n, path, "expected a list, got " + n.describe());
}


const Node& MatrixNode::at(Eigen::Index i, Eigen::Index j) const {
  return rows_form ? node.items[static_cast<size_t>(i)].items[static_cast<size_t>(j)] : node;
}
std::string MatrixNode::path_at(Eigen::Index i, Eigen::Index j) const {
  return rows_form ? path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]" : path;
}
const Node& MatrixNode::row(Eigen::Index i) const { return rows_form ? node.items[static_cast<size_t>(i)] : node; }
std::string MatrixNode::path_row(Eigen::Index i) const { return rows_form ? index(path, static_cast<size_t>(i)) : path; }

void check_matrix_size(const Node& n, const std::string& path, long long rows, long long cols) {
  unsigned long long entries = 0;
  const bool overflow = __builtin_mul_overflow(static_cast<unsigned long long>(rows),
                                               static_cast<unsigned long long>(cols), &entries);
  if (!overflow && rows <= limits::kMatrixDimension && cols <= limits::kMatrixDimension &&
      entries <= static_cast<unsigned long long>(limits::kMatrixEntries))
    return;
  fail(n, path, std::to_string(rows) + "x" + std::to_string(cols) + " matrix: " +
                    (overflow ? std::string("more than 2^64") : std::to_string(entries)) +
                    " entries, more than the limit of " + std::to_string(limits::kMatrixEntries) + " (and at most " +
                    std::to_string(limits::kMatrixDimension) + " rows or columns)");
}

/// A matrix: list of rows, or {eye: n[, scale: s]}, {zeros: n | [r, c]}, {diag: [..]}.
Eigen::MatrixXd matrix(const Node& n, const std::string& path) {
  if (n.is_seq()) {
    const Eigen::Index rows = static_cast<Eigen::Index>(n.items.size());
    if (rows == 0) return Eigen::MatrixXd(0, 0);
    Eigen::Index cols = -1;
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Node& r = n.items[static_cast<size_t>(i)];
      if (!r.is_seq()) {
        fail(r, index(path, static_cast<size_t>(i)),
             "expected a matrix as a list of rows (e.g. [[1, 0], [0, 1]]); this row is " + r.describe());
      }
      const Eigen::Index c = static_cast<Eigen::Index>(r.items.size());
      if (cols >= 0 && c != cols) {
        fail(r, index(path, static_cast<size_t>(i)),
             "ragged matrix: row " + std::to_string(i) + " has " + std::to_string(c) + " entries, row 0 has " +
                 std::to_string(cols));
      }
      cols = c;
    }
    check_matrix_size(n, path, rows, cols);
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = 0; j < cols; ++j) {
        M(i, j) = number(n.items[static_cast<size_t>(i)].items[static_cast<size_t>(j)],
                         path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
      }
    }
    return M;
  }
  if (n.is_map()) {
    MapReader m(n, path, {"eye", "zeros", "diag", "scale"});
    const int forms = int(m.has("eye")) + int(m.has("zeros")) + int(m.has("diag"));
    if (forms != 1) fail(n, path, "a matrix shorthand needs exactly one of eye, zeros, diag");
    if (m.has("scale") && !m.has("eye")) fail(*m.opt("scale"), m.path("scale"), "scale is only allowed with eye");
    auto dim = [&](const Node& d, const std::string& p) {
      const long long v = integer(d, p);
      if (v < 0) fail(d, p, "dimension must be >= 0, got " + std::to_string(v));
      return v;
    };
    if (const Node* e = m.opt("eye")) {
      const long long k = dim(*e, m.path("eye"));
      check_matrix_size(n, path, k, k);
      const double s = m.has("scale") ? number(*m.opt("scale"), m.path("scale")) : 1.0;
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(k, k);  // not s * I: no -0 off the diagonal
      M.diagonal().setConstant(s);
      return M;
    }
    if (const Node* z = m.opt("zeros")) {
      if (z->is_seq()) {
        if (z->items.size() != 2) fail(*z, m.path("zeros"), "expected [rows, cols]");
        const long long r = dim(z->items[0], index(m.path("zeros"), 0));
        const long long c = dim(z->items[1], index(m.path("zeros"), 1));
        check_matrix_size(n, path, r, c);
        return Eigen::MatrixXd::Zero(r, c);
      }
      const long long k = dim(*z, m.path("zeros"));
      check_matrix_size(n, path, k, k);
      return Eigen::MatrixXd::Zero(k, k);
    }
    const Node& d = seq(m.req("diag"), m.path("diag"));
    check_matrix_size(n, path, static_cast<long long>(d.items.size()), static_cast<long long>(d.items.size()));
    Eigen::VectorXd v(static_cast<Eigen::Index>(d.items.size()));
    for (size_t i = 0; i < d.items.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(d.items[i], index(m.path("diag"), i));
    return v.asDiagonal();
  }
  fail(n, path, "expected a matrix (list of rows, or {eye: n}, {zeros: [r, c]}, {diag: [..]}), got " + n.describe());
}

/// Parses a matrix and checks its shape (rows/cols < 0: free). `what` names
/// the expected shape symbolically, e.g. "m_i x n_x".
Eigen::MatrixXd matrix(const Node& n, const std::string& path, Eigen::Index rows, Eigen::Index cols,
                       const std::string& what) {
  Eigen::MatrixXd M = matrix(n, path);
  const Eigen::Index r = rows >= 0 ? rows : M.rows();
  const Eigen::Index c = cols >= 0 ? cols : M.cols();
  if (M.size() == 0 && r * c == 0) return Eigen::MatrixXd(r, c);  // [] fits any empty shape
  if (M.rows() != r || M.cols() != c) {
    const std::string want = (rows >= 0 ? std::to_string(rows) : std::string("m")) + "x" +
                             (cols >= 0 ? std::to_string(cols) : std::string("n"));
    fail(n, path, "expected " + want + " (" + what + "), got " + shape(M.rows(), M.cols()));
  }
  return M;
}

/// A vector: list of numbers, or one number meaning "all entries equal"
/// (only where the size is known, size >= 0).
Eigen::VectorXd vector(const Node& n, const std::string& path, Eigen::Index size, const std::string& what) {
  if (n.is_scalar()) {
    const double v = number(n, path);
    if (size < 0) fail(n, path, "a single number needs a known size; write the vector as a list");
    return Eigen::VectorXd::Constant(size, v);
  }
  if (!n.is_seq()) fail(n, path, "expected a vector (list of numbers, or one number for all entries), got " + n.describe());
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.items.size()));
  for (size_t i = 0; i < n.items.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(n.items[i], index(path, i));
  if (size >= 0 && v.size() != size) {
    fail(n, path, "expected " + std::to_string(size) + " entries (" + what + "), got " + std::to_string(v.size()));
  }
  return v;
}

std::pair<double, double> interval(const Node& n, const std::string& path) {
  if (!n.is_seq() || n.items.size() != 2) fail(n, path, "expected an interval [start, end], got " + n.describe());
  const double a = number(n.items[0], index(path, 0));
  const double b = number(n.items[1], index(path, 1));
  if (a < 0.0) fail(n.items[0], index(path, 0), "start must be >= 0, got " + fmt(a));
  if (!(b > a)) fail(n, path, "start must be < end, got [" + fmt(a) + ", " + fmt(b) + "]");
  return {a, b};
}

/// Checks that a muparser expression of t parses and evaluates.
void check_expression(const Node& n, const std::string& path, const std::string& expr) {
  try {
    mu::Parser p;
    double t = 0.0;
    p.DefineVar("t", &t);
    p.DefineConst("pi", 3.14159265358979323846);
    p.SetExpr(expr);
    (void)p.Eval();
  } catch (const mu::Parser::exception_type& e) {
    fail(n, path, "expression '" + printable(expr) + "' does not parse: " + printable(e.GetMsg()) +
                      " (variables: t [s]; constants: pi)");
  }
}

/// Sorted, non-overlapping list of intervals (touching allowed).
std::vector<std::pair<double, double>> interval_list(const Node& node, const std::string& path) {
  const Node& iv = seq(node, path, true);
  std::vector<std::pair<double, double>> out;
  for (size_t i = 0; i < iv.items.size(); ++i) {
    const std::string ip = index(path, i);
    const auto cur = interval(iv.items[i], ip);
    if (!out.empty()) {
      const auto& prev = out.back();
      if (cur.first < prev.first) {
        fail(iv.items[i], ip, "intervals must be sorted by start: [" + fmt(cur.first) + ", " + fmt(cur.second) +
                                  "] comes after [" + fmt(prev.first) + ", " + fmt(prev.second) + "]");
      }
      if (cur.first < prev.second) {
        fail(iv.items[i], ip, "interval [" + fmt(cur.first) + ", " + fmt(cur.second) + "] overlaps the previous one [" +
                                  fmt(prev.first) + ", " + fmt(prev.second) + "]");
      }
    }
    out.push_back(cur);
  }
  return out;
}

}  // namespace resbed::spec
