/// @file scenario.cpp
/// Scenario loader: YAML tree -> validated Scenario. Every problem becomes a
/// ScenarioError(file, line, key.path, reason) naming the offending node.
/// The format is documented in docs/scenarios.md; keep the two in sync.
#include "resbed/scenario.hpp"

#include <algorithm>
#include <filesystem>
#include <charconv>
#include <cmath>
#include <limits>
#include <regex>
#include <set>

#include <muParser.h>

#include "resbed/errors.hpp"
#include "resbed/messages.hpp"
#include "scenario_tree.hpp"

namespace resbed {

using scenario_detail::Node;
constexpr int node_id_plant = node_id::kPlant;

namespace {

// ----------------------------------------------------------------- helpers

[[noreturn]] void fail(const Node& n, const std::string& path, const std::string& reason) {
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

/// Reads one YAML map: rejects unknown keys up front (so a typo is reported
/// as such rather than as the missing key it was meant to be).
class MapReader {
 public:
  MapReader(const Node& n, std::string path, std::vector<std::string> allowed)
      : node_(n), path_(std::move(path)), allowed_(std::move(allowed)) {
    if (n.is_null()) return;  // an empty section reads as an empty map
    if (!n.is_map()) fail(n, path_, "expected a map, got " + n.describe());
    for (size_t i = 0; i < n.keys.size(); ++i) {
      const std::string& k = n.keys[i];
      if (std::find(allowed_.begin(), allowed_.end(), k) != allowed_.end()) continue;
      std::string reason = "unknown key";
      std::string best;
      size_t best_d = std::numeric_limits<size_t>::max();
      for (const auto& a : allowed_) {
        const size_t d = edit_distance(k, a);
        if (d < best_d) best_d = d, best = a;
      }
      if (!best.empty() && best_d <= std::max<size_t>(2, k.size() / 3)) reason += " (did you mean '" + best + "'?)";
      std::string list;
      for (const auto& a : allowed_) list += (list.empty() ? "" : ", ") + a;
      fail(n.values[i], child(path_, k), reason + "; allowed here: " + list);
    }
  }
  const Node* opt(const std::string& key) const { return node_.is_map() ? node_.find(key) : nullptr; }
  const Node& req(const std::string& key) const {
    const Node* v = opt(key);
    if (v == nullptr) fail(node_, child(path_, key), "missing required key '" + key + "'");
    return *v;
  }
  bool has(const std::string& key) const { return opt(key) != nullptr; }
  std::string path(const std::string& key) const { return child(path_, key); }
  const Node& node() const { return node_; }

 private:
  const Node& node_;
  std::string path_;
  std::vector<std::string> allowed_;
};

double number(const Node& n, const std::string& path) {
  if (!n.is_scalar() || n.quoted) fail(n, path, "expected a number, got " + n.describe());
  std::string s = n.scalar;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected a number, got " + n.describe());
  }
  if (!std::isfinite(v)) fail(n, path, "expected a finite number, got " + n.describe());
  return v;
}

long long integer(const Node& n, const std::string& path) {
  if (!n.is_scalar() || n.quoted) fail(n, path, "expected an integer, got " + n.describe());
  std::string s = n.scalar;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected an integer, got " + n.describe());
  }
  return v;
}

uint64_t unsigned64(const Node& n, const std::string& path) {
  if (!n.is_scalar() || n.quoted) fail(n, path, "expected a non-negative integer, got " + n.describe());
  const std::string& s = n.scalar;
  uint64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    fail(n, path, "expected a non-negative integer (uint64), got " + n.describe());
  }
  return v;
}

bool boolean(const Node& n, const std::string& path) {
  if (n.is_scalar() && !n.quoted) {
    if (n.scalar == "true" || n.scalar == "True" || n.scalar == "TRUE") return true;
    if (n.scalar == "false" || n.scalar == "False" || n.scalar == "FALSE") return false;
  }
  fail(n, path, "expected true or false, got " + n.describe());
}

std::string text(const Node& n, const std::string& path) {
  if (!n.is_scalar()) fail(n, path, "expected a string, got " + n.describe());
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

const Node& seq(const Node& n, const std::string& path, bool null_is_empty = false) {
  if (n.is_seq() || (null_is_empty && n.is_null())) return n;
  fail(n, path, "expected a list, got " + n.describe());
}

/// Element node and key path of entry (i, j) of a matrix written as rows.
struct MatrixNode {
  const Node& node;
  std::string path;
  bool rows_form;
  const Node& at(Eigen::Index i, Eigen::Index j) const {
    return rows_form ? node.items[static_cast<size_t>(i)].items[static_cast<size_t>(j)] : node;
  }
  std::string path_at(Eigen::Index i, Eigen::Index j) const {
    return rows_form ? path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]" : path;
  }
  const Node& row(Eigen::Index i) const { return rows_form ? node.items[static_cast<size_t>(i)] : node; }
  std::string path_row(Eigen::Index i) const { return rows_form ? index(path, static_cast<size_t>(i)) : path; }
};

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
      if (v < 0 || v > 100000) fail(d, p, "dimension must be in 0..100000, got " + std::to_string(v));
      return static_cast<Eigen::Index>(v);
    };
    if (const Node* e = m.opt("eye")) {
      const Eigen::Index k = dim(*e, m.path("eye"));
      const double s = m.has("scale") ? number(*m.opt("scale"), m.path("scale")) : 1.0;
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(k, k);  // not s * I: no -0 off the diagonal
      M.diagonal().setConstant(s);
      return M;
    }
    if (const Node* z = m.opt("zeros")) {
      if (z->is_seq()) {
        if (z->items.size() != 2) fail(*z, m.path("zeros"), "expected [rows, cols]");
        return Eigen::MatrixXd::Zero(dim(z->items[0], index(m.path("zeros"), 0)),
                                     dim(z->items[1], index(m.path("zeros"), 1)));
      }
      const Eigen::Index k = dim(*z, m.path("zeros"));
      return Eigen::MatrixXd::Zero(k, k);
    }
    const Node& d = seq(m.req("diag"), m.path("diag"));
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

// ---------------------------------------------------------------- sections

void parse_integrator(const Node& n, const std::string& path, IntegratorSpec& I) {
  MapReader ir(n, path, {"rtol", "atol", "max_internal_step", "max_num_steps"});
  if (const Node* v = ir.opt("rtol")) I.rtol = positive(*v, ir.path("rtol"));
  if (const Node* v = ir.opt("atol")) I.atol = positive(*v, ir.path("atol"));
  if (const Node* v = ir.opt("max_internal_step")) I.max_internal_step = non_negative(*v, ir.path("max_internal_step"));
  if (const Node* v = ir.opt("max_num_steps")) {
    const long long k = integer(*v, ir.path("max_num_steps"));
    if (k < 1 || k > std::numeric_limits<int>::max()) fail(*v, ir.path("max_num_steps"), "must be a positive int, got " + std::to_string(k));
    I.max_num_steps = static_cast<int>(k);
  }
}

Eigen::MatrixXd parse_topology(const Node& n) {
  MapReader t(n, "topology", {"adjacency", "laplacian", "ring"});
  const int forms = int(t.has("adjacency")) + int(t.has("laplacian")) + int(t.has("ring"));
  if (n.is_null() || forms == 0) fail(n, "topology", "exactly one of adjacency, laplacian, ring is required");
  if (forms > 1) fail(n, "topology", "give exactly one of adjacency, laplacian, ring (got " + std::to_string(forms) + ")");

  if (const Node* r = t.opt("ring")) {
    const long long N = integer(*r, t.path("ring"));
    if (N < 2 || N > 10000) fail(*r, t.path("ring"), "ring size must be in 2..10000, got " + std::to_string(N));
    Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(N, N);
    for (long long i = 0; i < N; ++i) {
      adj(i, (i + 1) % N) = 1.0;
      adj(i, (i + N - 1) % N) = 1.0;
    }
    return adj;
  }
  const bool lap = t.has("laplacian");
  const std::string key = lap ? "laplacian" : "adjacency";
  const Node& mn = t.req(key);
  const std::string path = t.path(key);
  const Eigen::MatrixXd M = matrix(mn, path);
  if (M.rows() == 0) fail(mn, path, "the graph needs at least one agent");
  if (M.rows() != M.cols()) fail(mn, path, "expected a square N x N matrix, got " + shape(M.rows(), M.cols()));
  const MatrixNode at{mn, path, mn.is_seq()};
  const Eigen::Index N = M.rows();
  Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(N, N);
  for (Eigen::Index i = 0; i < N; ++i) {
    for (Eigen::Index j = 0; j < N; ++j) {
      const std::string ij = std::to_string(i + 1) + std::to_string(j + 1);
      if (lap) {
        if (i != j && M(i, j) > 0.0) {
          fail(at.at(i, j), at.path_at(i, j), "Laplacian off-diagonal entries must be <= 0, got L_" + ij + " = " + fmt(M(i, j)));
        }
        if (i != j) adj(i, j) = -M(i, j);
      } else {
        if (i == j && M(i, j) != 0.0) {
          fail(at.at(i, j), at.path_at(i, j), "adjacency diagonal must be 0 (no self loops), got a_" + ij + " = " + fmt(M(i, j)));
        }
        if (M(i, j) < 0.0) fail(at.at(i, j), at.path_at(i, j), "adjacency entries must be >= 0, got a_" + ij + " = " + fmt(M(i, j)));
        adj(i, j) = M(i, j);
      }
    }
    if (lap) {
      const double sum = M.row(i).sum();
      const double scale = std::max(1.0, M.row(i).cwiseAbs().maxCoeff());
      if (std::abs(sum) > 1e-9 * scale) {
        fail(at.row(i), at.path_row(i), "Laplacian rows must sum to 0, row " + std::to_string(i + 1) + " sums to " + fmt(sum));
      }
    }
  }
  return adj;
}

/// model: ch3_multi_disturbance, (3.1)-(3.5) (docs/scenarios.md, thesis-notes rows 22-29).
void parse_ch3_plant(const Node& n, int N, PlantSpec& plant) {
  MapReader p(n, "plant", {"model", "A", "Bw", "G", "U1", "U2", "g_gain", "h_gain", "omega", "w_bound", "v_bound",
                           "x0", "integrator", "sensors"});
  Ch3PlantSpec& c = plant.ch3;
  LinearExosystemSpec& L = plant.linear;
  const Node& an = p.req("A");
  L.A = matrix(an, p.path("A"));
  if (L.A.rows() == 0 || L.A.rows() != L.A.cols())
    fail(an, p.path("A"), "expected a square n_x x n_x matrix with n_x >= 1, got " + shape(L.A.rows(), L.A.cols()));
  const Eigen::Index nx = L.A.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx);
  c.Bw = matrix(p.req("Bw"), p.path("Bw"), nx, -1, "n_x x n_w" + nxs);
  if (const Node* v = p.opt("g_gain")) c.g_gain = number(*v, p.path("g_gain"));
  if (const Node* v = p.opt("h_gain")) c.h_gain = number(*v, p.path("h_gain"));
  if (const Node* v = p.opt("omega")) c.omega = non_negative(*v, p.path("omega"));
  if (const Node* v = p.opt("w_bound")) c.w_bound = non_negative(*v, p.path("w_bound"));
  if (const Node* v = p.opt("v_bound")) c.v_bound = non_negative(*v, p.path("v_bound"));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(nx, nx);
  c.G = p.has("G") ? matrix(*p.opt("G"), p.path("G"), nx, nx, "n_x x n_x" + nxs) : I;
  c.U1 = p.has("U1") ? matrix(*p.opt("U1"), p.path("U1"), nx, nx, "n_x x n_x" + nxs) : Eigen::MatrixXd(std::abs(c.g_gain) * I);
  c.U2 = p.has("U2") ? matrix(*p.opt("U2"), p.path("U2"), nx, nx, "n_x x n_x" + nxs) : Eigen::MatrixXd(std::abs(c.h_gain) * I);
  L.x0 = vector(p.req("x0"), p.path("x0"), nx, "n_x");
  L.F = Eigen::MatrixXd(nx, 0);
  L.noise.kind = c.w_bound > 0 && c.Bw.cols() > 0 ? "uniform_ball" : "none";
  L.noise.bound_sq = L.noise.kind == "none" ? 0.0 : c.w_bound * c.w_bound;
  if (const Node* in = p.opt("integrator")) parse_integrator(*in, p.path("integrator"), plant.integrator);

  const Node& sl = seq(p.req("sensors"), p.path("sensors"));
  if (static_cast<int>(sl.items.size()) != N)
    fail(sl, p.path("sensors"), "expected one sensor per agent (N = " + std::to_string(N) + " from topology), got " +
                                    std::to_string(sl.items.size()));
  std::map<int, size_t> seen;
  Eigen::Index nv = -1;
  for (size_t s = 0; s < sl.items.size(); ++s) {
    const std::string sp = index(p.path("sensors"), s);
    MapReader sr(sl.items[s], sp, {"agent", "C", "H", "Dv", "D1", "D2", "S", "d0"});
    if (sl.items[s].is_null()) fail(sl.items[s], sp, "expected a map, got nothing (null)");
    SensorSpec sensor;
    const Node& an2 = sr.req("agent");
    const long long id = integer(an2, sr.path("agent"));
    if (id < 1 || id > N) fail(an2, sr.path("agent"), "agent id must be in 1.." + std::to_string(N) + ", got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end())
      fail(an2, sr.path("agent"), "duplicate sensor for agent " + std::to_string(id) + " (also plant.sensors[" + std::to_string(it->second) + "])");
    seen[static_cast<int>(id)] = s;
    sensor.agent = static_cast<int>(id);
    ChannelSpec ch;
    ch.C = matrix(sr.req("C"), sr.path("C"), -1, nx, "m x n_x" + nxs);
    if (ch.C.rows() == 0) fail(sr.req("C"), sr.path("C"), "a sensor needs at least one row");
    const Eigen::Index m = ch.C.rows();
    const std::string ms = " with m = " + std::to_string(m) + " (rows of C)";
    Ch3SensorSpec& k = sensor.ch3;
    k.H = matrix(sr.req("H"), sr.path("H"), m, nx, "m x n_x" + ms + nxs);
    k.Dv = matrix(sr.req("Dv"), sr.path("Dv"), m, nv, "m x n_v" + ms + (nv >= 0 ? ", n_v of the first sensor" : ""));
    nv = k.Dv.cols();
    const Node& sn = sr.req("S");
    k.S = matrix(sn, sr.path("S"));
    if (k.S.rows() != k.S.cols()) fail(sn, sr.path("S"), "expected a square p_i x p_i matrix, got " + shape(k.S.rows(), k.S.cols()));
    const Eigen::Index pi = k.S.rows();
    k.D1 = matrix(sr.req("D1"), sr.path("D1"), m, pi, "m x p_i" + ms + ", p_i = " + std::to_string(pi) + " (size of S)");
    k.D2 = matrix(sr.req("D2"), sr.path("D2"), m, -1, "m x n_f" + ms);
    k.d0 = vector(sr.req("d0"), sr.path("d0"), pi, "p_i = " + std::to_string(pi));
    sensor.channels.push_back(ch);
    L.sensors.push_back(std::move(sensor));
  }
  std::sort(L.sensors.begin(), L.sensors.end(), [](const SensorSpec& a, const SensorSpec& b) { return a.agent < b.agent; });
  // The linear part: d = [d_1; ...; d_N], S = diag(S_i), B = 0, channel D = D1_i in d_i's columns.
  Eigen::Index nd = 0;
  for (const auto& s : L.sensors) nd += s.ch3.S.rows();
  L.S = Eigen::MatrixXd::Zero(nd, nd);
  L.d0 = Eigen::VectorXd::Zero(nd);
  L.B = Eigen::MatrixXd::Zero(nx, nd);
  Eigen::Index o = 0;
  for (auto& s : L.sensors) {
    const Eigen::Index pi = s.ch3.S.rows();
    L.S.block(o, o, pi, pi) = s.ch3.S;
    L.d0.segment(o, pi) = s.ch3.d0;
    s.channels[0].D = Eigen::MatrixXd::Zero(s.channels[0].C.rows(), nd);
    s.channels[0].D.middleCols(o, pi) = s.ch3.D1;
    o += pi;
  }
}

void parse_plant(const Node& n, int N, PlantSpec& plant) {
  if (n.is_null()) fail(n, "plant", "expected a map, got nothing (null)");
  if (const Node* mn = n.is_map() ? n.find("model") : nullptr; mn && mn->is_scalar() && mn->scalar == "ch3_multi_disturbance") {
    plant.model = mn->scalar;
    parse_ch3_plant(n, N, plant);
    return;
  }
  MapReader p(n, "plant", {"model", "A", "B", "S", "F", "x0", "d0", "noise", "integrator", "sensors"});
  plant.model = nonempty_text(p.req("model"), p.path("model"));
  if (plant.model != "linear_exosystem") {
    fail(p.req("model"), p.path("model"), "unknown plant model '" + plant.model + "' (supported: linear_exosystem, ch3_multi_disturbance)");
  }
  LinearExosystemSpec& L = plant.linear;
  const Node& an = p.req("A");
  L.A = matrix(an, p.path("A"));
  if (L.A.rows() == 0 || L.A.rows() != L.A.cols()) {
    fail(an, p.path("A"), "expected a square n_x x n_x matrix with n_x >= 1, got " + shape(L.A.rows(), L.A.cols()));
  }
  const Eigen::Index nx = L.A.rows();
  const Node& sn = p.req("S");
  L.S = matrix(sn, p.path("S"));
  if (L.S.rows() != L.S.cols()) fail(sn, p.path("S"), "expected a square n_d x n_d matrix, got " + shape(L.S.rows(), L.S.cols()));
  const Eigen::Index nd = L.S.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx), nds = ", n_d = " + std::to_string(nd);
  L.B = matrix(p.req("B"), p.path("B"), nx, nd, "n_x x n_d" + nxs + nds);
  if (const Node* f = p.opt("F")) {
    L.F = matrix(*f, p.path("F"), nx, -1, "n_x x n_u" + nxs);
  } else {
    L.F = Eigen::MatrixXd(nx, 0);
  }
  L.x0 = vector(p.req("x0"), p.path("x0"), nx, "n_x");
  if (nd > 0 || p.has("d0")) {
    L.d0 = vector(p.req("d0"), p.path("d0"), nd, "n_d");
  } else {
    L.d0 = Eigen::VectorXd(0);
  }

  if (const Node* nn = p.opt("noise")) {
    MapReader nr(*nn, p.path("noise"), {"kind", "bound_sq"});
    if (const Node* k = nr.opt("kind")) L.noise.kind = nonempty_text(*k, nr.path("kind"));
    if (L.noise.kind != "none" && L.noise.kind != "uniform_ball") {
      fail(nr.req("kind"), nr.path("kind"), "unknown noise kind '" + L.noise.kind + "' (expected none or uniform_ball)");
    }
    if (L.noise.kind == "uniform_ball") {
      L.noise.bound_sq = non_negative(nr.req("bound_sq"), nr.path("bound_sq"));
      if (nd == 0) fail(nr.req("kind"), nr.path("kind"), "uniform_ball noise acts on d, but n_d = 0");
    } else if (const Node* b = nr.opt("bound_sq")) {
      L.noise.bound_sq = non_negative(*b, nr.path("bound_sq"));
      if (L.noise.bound_sq != 0.0) fail(*b, nr.path("bound_sq"), "has no effect with kind: none (set kind: uniform_ball)");
    }
  }

  if (const Node* in = p.opt("integrator")) parse_integrator(*in, p.path("integrator"), plant.integrator);

  const Node& sl = seq(p.req("sensors"), p.path("sensors"));
  if (static_cast<int>(sl.items.size()) != N) {
    fail(sl, p.path("sensors"), "expected one sensor per agent (N = " + std::to_string(N) + " from topology), got " +
                                    std::to_string(sl.items.size()));
  }
  std::map<int, size_t> seen;
  for (size_t s = 0; s < sl.items.size(); ++s) {
    const std::string sp = index(p.path("sensors"), s);
    MapReader sr(sl.items[s], sp, {"agent", "channels", "C", "D"});
    if (sl.items[s].is_null()) fail(sl.items[s], sp, "expected a map, got nothing (null)");
    SensorSpec sensor;
    const Node& an2 = sr.req("agent");
    const long long id = integer(an2, sr.path("agent"));
    if (id < 1 || id > N) fail(an2, sr.path("agent"), "agent id must be in 1.." + std::to_string(N) + ", got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end()) {
      fail(an2, sr.path("agent"), "duplicate sensor for agent " + std::to_string(id) + " (also plant.sensors[" + std::to_string(it->second) + "])");
    }
    seen[static_cast<int>(id)] = s;
    sensor.agent = static_cast<int>(id);
    auto read_channel = [&](const Node* c_node, const Node* d_node, const std::string& base, const Node& owner) {
      ChannelSpec ch;
      if (c_node == nullptr) fail(owner, child(base, "C"), "missing required key 'C'");
      ch.C = matrix(*c_node, child(base, "C"), -1, nx, "m x n_x" + nxs);
      if (ch.C.rows() == 0) fail(*c_node, child(base, "C"), "a channel needs at least one row");
      const Eigen::Index m = ch.C.rows();
      if (d_node != nullptr) {
        ch.D = matrix(*d_node, child(base, "D"), m, nd, "m x n_d with m = " + std::to_string(m) + " (rows of C)" + nds);
      } else {
        ch.D = Eigen::MatrixXd::Zero(m, nd);
      }
      return ch;
    };
    if (const Node* chs = sr.opt("channels")) {
      if (sr.has("C") || sr.has("D")) {
        fail(sr.has("C") ? *sr.opt("C") : *sr.opt("D"), sr.path(sr.has("C") ? "C" : "D"),
             "use either channels: [...] or the compact C/D form, not both");
      }
      seq(*chs, sr.path("channels"));
      if (chs->items.empty()) fail(*chs, sr.path("channels"), "a sensor needs at least one channel");
      for (size_t c = 0; c < chs->items.size(); ++c) {
        const std::string cp = index(sr.path("channels"), c);
        MapReader cr(chs->items[c], cp, {"C", "D"});
        sensor.channels.push_back(read_channel(cr.opt("C"), cr.opt("D"), cp, chs->items[c]));
      }
    } else {
      if (!sr.has("C")) fail(sl.items[s], sr.path("channels"), "missing required key 'channels' (or the compact form C, D)");
      sensor.channels.push_back(read_channel(sr.opt("C"), sr.opt("D"), sp, sl.items[s]));
    }
    L.sensors.push_back(std::move(sensor));
  }
  std::sort(L.sensors.begin(), L.sensors.end(), [](const SensorSpec& a, const SensorSpec& b) { return a.agent < b.agent; });
}

const std::vector<std::string> kAgentKeys = {"id", "estimator", "luenberger", "event_resilient", "three_stage", "hinf_baseline", "actuations"};

void check_expression(const Node& n, const std::string& path, const std::string& expr);

/// The `event_resilient:` section of an agent (chapter 4, EventResilientSpec).
void parse_event_resilient(const Node& n, const std::string& path, const LinearExosystemSpec& lin, int m, int nu,
                           bool gains_optional, EventResilientSpec& est) {
  MapReader r(n, path, {"K", "G", "M", "J", "W", "x0", "d0", "eps_hat0", "compensation", "compensation_sign", "a1",
                        "a2", "epsilon", "phi", "oracle_signal", "oracle_from", "disturbance_observer", "trigger",
                        "rho", "q", "varsigma", "varpi0", "sigma", "integrator"});
  if (n.is_null()) fail(n, path, "expected a map, got nothing (null)");
  const int nx = lin.state_size(), nd = lin.disturbance_size();
  const std::string ms = "m_i = " + std::to_string(m) + " sensor rows";
  if (nd == 0) fail(n, path, "the event_resilient estimator needs an exosystem disturbance (plant S with n_d > 0)");
  if (nu != 1)
    fail(n, path, "the event_resilient estimator needs a scalar deception input: plant F must be n_x x 1 (got n_u = " +
                      std::to_string(nu) + ")");
  // The designed gains (zero when a design is about to compute them).
  auto gain = [&](const char* key, int rows, int cols, const std::string& what) -> Eigen::MatrixXd {
    if (gains_optional && !r.has(key)) return Eigen::MatrixXd::Zero(rows, cols);
    return matrix(r.req(key), r.path(key), rows, cols, what);
  };
  est.K = gain("K", nx, m, "n_x x m_i, " + ms);
  est.G = gain("G", nd, m, "n_d x m_i, " + ms);
  est.M = gain("M", nx, nx, "n_x x n_x");
  est.J = gain("J", nd, nx, "n_d x n_x");
  est.W = matrix(r.req("W"), r.path("W"), 1, m, "1 x m_i, " + ms);
  est.x0 = r.has("x0") ? vector(*r.opt("x0"), r.path("x0"), nx, "n_x") : Eigen::VectorXd::Zero(nx);
  est.d0 = r.has("d0") ? vector(*r.opt("d0"), r.path("d0"), nd, "n_d") : Eigen::VectorXd::Zero(nd);
  if (const Node* v = r.opt("eps_hat0")) est.eps_hat0 = non_negative(*v, r.path("eps_hat0"));
  if (const Node* v = r.opt("compensation")) {
    est.compensation = nonempty_text(*v, r.path("compensation"));
    if (est.compensation != "adaptive" && est.compensation != "none" && est.compensation != "oracle")
      fail(*v, r.path("compensation"), "unknown compensation '" + est.compensation + "' (supported: adaptive, none, oracle)");
  }
  if (const Node* v = r.opt("compensation_sign")) {
    est.compensation_sign = number(*v, r.path("compensation_sign"));
    if (est.compensation_sign != 1.0 && est.compensation_sign != -1.0)
      fail(*v, r.path("compensation_sign"), "must be -1 (as printed in (4.21)) or 1, got " + fmt(est.compensation_sign));
  }
  if (const Node* v = r.opt("a1")) est.a1 = positive(*v, r.path("a1"));
  if (const Node* v = r.opt("a2")) est.a2 = positive(*v, r.path("a2"));
  if (const Node* v = r.opt("epsilon")) est.epsilon = positive(*v, r.path("epsilon"));
  if (const Node* v = r.opt("phi")) {
    est.phi = nonempty_text(*v, r.path("phi"));
    check_expression(*v, r.path("phi"), est.phi);
  }
  if (const Node* v = r.opt("oracle_signal")) {
    est.oracle_signal = nonempty_text(*v, r.path("oracle_signal"));
    check_expression(*v, r.path("oracle_signal"), est.oracle_signal);
  }
  if (const Node* v = r.opt("oracle_from")) est.oracle_from = non_negative(*v, r.path("oracle_from"));
  if (est.compensation == "oracle" && est.oracle_signal.empty())
    fail(r.req("compensation"), r.path("compensation"), "compensation 'oracle' needs oracle_signal (the true f(t))");
  if (est.compensation != "oracle" && !est.oracle_signal.empty())
    fail(*r.opt("oracle_signal"), r.path("oracle_signal"), "oracle_signal is only used with compensation: oracle");
  if (const Node* v = r.opt("disturbance_observer")) est.disturbance_observer = boolean(*v, r.path("disturbance_observer"));
  if (const Node* v = r.opt("trigger")) {
    est.trigger = nonempty_text(*v, r.path("trigger"));
    if (est.trigger != "event" && est.trigger != "periodic")
      fail(*v, r.path("trigger"), "unknown trigger '" + est.trigger + "' (supported: event, periodic)");
  }
  if (const Node* v = r.opt("rho")) est.rho = positive(*v, r.path("rho"));
  if (const Node* v = r.opt("q")) est.q = positive(*v, r.path("q"));
  if (const Node* v = r.opt("varsigma")) est.varsigma = positive(*v, r.path("varsigma"));
  if (const Node* v = r.opt("varpi0")) est.varpi0 = positive(*v, r.path("varpi0"));
  if (!(est.varpi0 > est.varsigma / est.rho))
    fail(r.has("varpi0") ? *r.opt("varpi0") : n, r.path("varpi0"),
         "(4.8) needs varpi0 > varsigma / rho = " + fmt(est.varsigma / est.rho) + ", got " + fmt(est.varpi0));
  if (const Node* v = r.opt("sigma")) est.sigma = positive(*v, r.path("sigma"));
  if (const Node* v = r.opt("integrator")) parse_integrator(*v, r.path("integrator"), est.integrator);
}


/// `three_stage:` / `hinf_baseline:` of an agent (chapter 3 estimators; the
/// plant must be ch3_multi_disturbance).
void parse_ch3_agent(const MapReader& ar, const PlantSpec& plant, AgentSpec& agent) {
  const std::string& kind = agent.estimator;
  if (plant.model != "ch3_multi_disturbance")
    fail(ar.req("estimator"), ar.path("estimator"), "estimator '" + kind + "' needs plant.model ch3_multi_disturbance, got '" + plant.model + "'");
  const SensorSpec& sensor = plant.linear.sensors[static_cast<size_t>(agent.id - 1)];
  const int nx = plant.linear.state_size(), m = sensor.output_size();
  const int pi = static_cast<int>(sensor.ch3.S.rows()), nf = static_cast<int>(sensor.ch3.D2.cols());
  const std::string dims = " with n_x = " + std::to_string(nx) + ", m_i = " + std::to_string(m);
  const Node& sec = ar.req(kind);
  if (sec.is_null()) fail(sec, ar.path(kind), "expected a map, got nothing (null)");
  auto gain = [](const MapReader& r, const char* key, int rows, int cols, const std::string& what) {
    return r.has(key) ? matrix(*r.opt(key), r.path(key), rows, cols, what) : Eigen::MatrixXd();
  };
  auto substeps = [&](const MapReader& r) {
    if (const Node* v = r.opt("substeps")) {
      const long long k = integer(*v, r.path("substeps"));
      if (k < 1 || k > 1000) fail(*v, r.path("substeps"), "must be in 1..1000, got " + std::to_string(k));
      return static_cast<int>(k);
    }
    return 4;
  };
  if (kind == "hinf_baseline") {
    MapReader r(sec, ar.path(kind), {"K", "M", "substeps", "x0"});
    HinfBaselineSpec& b = agent.hinf_baseline;
    // Gains are optional here (resbed design loads the scenario before they exist);
    // the estimator refuses to start without them.
    b.K = gain(r, "K", nx, m, "n_x x m_i" + dims);
    b.M = gain(r, "M", nx, nx, "n_x x n_x" + dims);
    b.substeps = substeps(r);
    b.x0 = r.has("x0") ? vector(*r.opt("x0"), r.path("x0"), nx, "n_x") : Eigen::VectorXd::Zero(nx);
    return;
  }
  MapReader r(sec, ar.path(kind), {"K", "M", "L", "Kn", "Mn", "J", "threshold", "epsilon", "M2", "switch_window",
                                   "switch_level", "switch_min_time", "alarm_hold", "substeps", "x0", "d0"});
  ThreeStageSpec& t = agent.three_stage;
  const std::string pd = ", p_i = " + std::to_string(pi) + " (size of the sensor's S)", fd = ", n_f = " + std::to_string(nf) + " (columns of D2)";
  t.K = gain(r, "K", nx, m, "n_x x m_i" + dims);
  t.M = gain(r, "M", nx, nx, "n_x x n_x" + dims);
  t.L = gain(r, "L", pi, m, "p_i x m_i" + dims + pd);
  t.Kn = gain(r, "Kn", nx, m, "n_x x m_i" + dims);
  t.Mn = gain(r, "Mn", nx, nx, "n_x x n_x" + dims);
  t.J = gain(r, "J", nf, m, "n_f x m_i" + dims + fd);
  if (const Node* v = r.opt("threshold")) t.threshold = positive(*v, r.path("threshold"));
  if (const Node* v = r.opt("epsilon")) t.epsilon = non_negative(*v, r.path("epsilon"));
  if (const Node* v = r.opt("M2")) t.M2 = positive(*v, r.path("M2"));
  if (const Node* v = r.opt("switch_window")) t.switch_window = positive(*v, r.path("switch_window"));
  if (const Node* v = r.opt("switch_level")) t.switch_level = positive(*v, r.path("switch_level"));
  if (const Node* v = r.opt("switch_min_time")) t.switch_min_time = non_negative(*v, r.path("switch_min_time"));
  if (const Node* v = r.opt("alarm_hold")) t.alarm_hold = non_negative(*v, r.path("alarm_hold"));
  t.substeps = substeps(r);
  t.x0 = r.has("x0") ? vector(*r.opt("x0"), r.path("x0"), nx, "n_x") : Eigen::VectorXd::Zero(nx);
  t.d0 = r.has("d0") ? vector(*r.opt("d0"), r.path("d0"), pi, "p_i") : Eigen::VectorXd::Zero(pi);
}

void parse_agents(const Node* defaults, const Node& list, const Eigen::MatrixXd& adj, const PlantSpec& plant,
                  bool gains_optional, std::vector<AgentSpec>& agents) {
  const int N = static_cast<int>(adj.rows());
  Node def;  // null: no defaults
  if (defaults != nullptr) {
    MapReader dr(*defaults, "agent_defaults", {"estimator", "luenberger", "event_resilient", "three_stage", "hinf_baseline", "actuations", "id"});
    if (const Node* id = dr.opt("id")) fail(*id, "agent_defaults.id", "an agent id cannot have a default");
    def = *defaults;
  }
  seq(list, "agents");
  if (static_cast<int>(list.items.size()) != N) {
    fail(list, "agents", "expected " + std::to_string(N) + " agents (N from topology), got " + std::to_string(list.items.size()));
  }
  const LinearExosystemSpec& lin = plant.linear;
  const int nx = lin.state_size(), nd = lin.disturbance_size(), nu = plant.input_size();
  std::map<int, size_t> seen;
  std::map<int, int> channel_owner;
  for (size_t k = 0; k < list.items.size(); ++k) {
    const std::string ap = index("agents", k);
    const Node& raw = list.items[k];
    if (!raw.is_map()) fail(raw, ap, "expected a map, got " + raw.describe());
    const Node merged = def.is_map() ? scenario_detail::deep_merge(def, raw) : raw;
    MapReader ar(merged, ap, kAgentKeys);
    AgentSpec agent;
    const Node& idn = ar.req("id");
    const long long id = integer(idn, ar.path("id"));
    if (id < 1 || id > N) fail(idn, ar.path("id"), "agent id must be in 1.." + std::to_string(N) + " (N from topology), got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end()) {
      fail(idn, ar.path("id"), "duplicate agent id " + std::to_string(id) + " (also agents[" + std::to_string(it->second) + "])");
    }
    seen[static_cast<int>(id)] = k;
    agent.id = static_cast<int>(id);
    if (const Node* e = ar.opt("estimator")) agent.estimator = nonempty_text(*e, ar.path("estimator"));
    if (agent.estimator != "luenberger" && agent.estimator != "event_resilient" && agent.estimator != "three_stage" &&
        agent.estimator != "hinf_baseline") {
      fail(ar.req("estimator"), ar.path("estimator"),
           "unknown estimator '" + agent.estimator + "' (supported: luenberger, event_resilient, three_stage, hinf_baseline)");
    }
    for (const char* other : {"luenberger", "event_resilient", "three_stage", "hinf_baseline"})
      if (agent.estimator != other)
        if (const Node* o = ar.opt(other))
          fail(*o, ar.path(other), "section '" + std::string(other) + "' does not belong to estimator '" + agent.estimator + "'");
    const int m_i = lin.sensors[static_cast<size_t>(id - 1)].output_size();
    if (agent.estimator == "three_stage" || agent.estimator == "hinf_baseline") {
      parse_ch3_agent(ar, plant, agent);
    } else if (agent.estimator == "event_resilient") {
      parse_event_resilient(ar.req("event_resilient"), ar.path("event_resilient"), lin, m_i, nu, gains_optional,
                            agent.event_resilient);
    } else {
      const Node& ln = ar.req("luenberger");
      MapReader lr(ln, ar.path("luenberger"), {"augmented", "K", "L", "L_per_neighbour", "z0"});
      if (ln.is_null()) fail(ln, ar.path("luenberger"), "expected a map, got nothing (null)");
      LuenbergerSpec& est = agent.luenberger;
      if (const Node* a = lr.opt("augmented")) est.augmented = boolean(*a, lr.path("augmented"));
      const int n = est.augmented ? nx + nd : nx;
      const int m = lin.sensors[static_cast<size_t>(id - 1)].output_size();
      const std::string nwhat = est.augmented ? "n = n_x + n_d = " + std::to_string(n) : "n = n_x = " + std::to_string(n);
      est.K = gains_optional && !lr.has("K")
                  ? Eigen::MatrixXd::Zero(n, m)
                  : matrix(lr.req("K"), lr.path("K"), n, m,
                           "n x m_i with " + nwhat + ", m_i = " + std::to_string(m) + " sensor rows");
      est.L = matrix(lr.req("L"), lr.path("L"), n, n, "n x n with " + nwhat);
      if (const Node* pn = lr.opt("L_per_neighbour")) {
        const std::string pp = lr.path("L_per_neighbour");
        if (!pn->is_map() && !pn->is_null()) fail(*pn, pp, "expected a map {neighbour id: matrix}, got " + pn->describe());
        for (size_t i = 0; i < pn->keys.size(); ++i) {
          const Node& v = pn->values[i];
          const std::string kp = child(pp, pn->keys[i]);
          Node keynode = v;
          keynode.kind = Node::Kind::kScalar;
          keynode.scalar = pn->keys[i];
          keynode.quoted = false;
          const long long j = integer(keynode, kp);
          if (j < 1 || j > N) fail(v, kp, "neighbour id must be in 1.." + std::to_string(N) + ", got " + std::to_string(j));
          if (!(adj(id - 1, j - 1) > 0.0)) {
            fail(v, kp, "agent " + std::to_string(j) + " is not a neighbour of agent " + std::to_string(id) + " (a_" +
                            std::to_string(id) + std::to_string(j) + " = 0)");
          }
          if (est.L_per_neighbour.count(static_cast<int>(j))) fail(v, kp, "duplicate neighbour " + std::to_string(j));
          est.L_per_neighbour[static_cast<int>(j)] = matrix(v, kp, n, n, "n x n with " + nwhat);
        }
      }
      if (const Node* z = lr.opt("z0")) {
        est.z0 = vector(*z, lr.path("z0"), n, nwhat);
      } else {
        est.z0 = Eigen::VectorXd::Zero(n);
      }
    }

    if (const Node* acts = ar.opt("actuations")) {
      seq(*acts, ar.path("actuations"), true);
      for (size_t c = 0; c < acts->items.size(); ++c) {
        const std::string cp = index(ar.path("actuations"), c);
        MapReader cr(acts->items[c], cp, {"channel", "nominal"});
        if (acts->items[c].is_null()) fail(acts->items[c], cp, "expected a map, got nothing (null)");
        const Node& chn = cr.req("channel");
        const long long ch = integer(chn, cr.path("channel"));
        if (nu == 0) fail(chn, cr.path("channel"), "the plant has no inputs (F has 0 columns)");
        if (ch < 0 || ch >= nu) fail(chn, cr.path("channel"), "input channel must be in 0.." + std::to_string(nu - 1) + " (n_u = " + std::to_string(nu) + "), got " + std::to_string(ch));
        if (auto it = channel_owner.find(static_cast<int>(ch)); it != channel_owner.end()) {
          fail(chn, cr.path("channel"), "input channel " + std::to_string(ch) + " is already driven by agent " + std::to_string(it->second));
        }
        channel_owner[static_cast<int>(ch)] = agent.id;
        ActuationSpec act;
        act.channel = static_cast<int>(ch);
        act.nominal = vector(cr.req("nominal"), cr.path("nominal"), 1, "one input channel");
        agent.actuations.push_back(std::move(act));
      }
      std::sort(agent.actuations.begin(), agent.actuations.end(),
                [](const ActuationSpec& a, const ActuationSpec& b) { return a.channel < b.channel; });
    }
    agents.push_back(std::move(agent));
  }
  std::sort(agents.begin(), agents.end(), [](const AgentSpec& a, const AgentSpec& b) { return a.id < b.id; });
}

/// Resolves one link selector against the scenario's links.
std::vector<LinkId> resolve_selector(const Node& n, const std::string& path, const Scenario& sc,
                                     const std::vector<LinkId>& all) {
  const std::string s = text(n, path);
  static const std::regex kind_re(R"(^\s*(measurement|estimate|actuation)\s*:\s*(.*?)\s*$)");
  static const std::regex est_re(R"(^(\d+)\s*->\s*(\d+)$)");
  static const std::regex meas_re(R"(^plant\s*->\s*(\d+)$)");
  static const std::regex act_re(R"(^(\d+)\s*->\s*plant\s*#\s*(\d+)$)");
  const std::string usage =
      " (expected estimate:J->I, measurement:plant->I, actuation:I->plant#C, or estimate:*, measurement:*, actuation:*)";
  std::smatch m;
  if (!std::regex_match(s, m, kind_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
  const std::string kind = m[1], spec = m[2];
  const int N = sc.agent_count();
  const LinkKind lk = kind == "measurement" ? LinkKind::kMeasurement : kind == "estimate" ? LinkKind::kEstimate : LinkKind::kActuation;
  if (spec == "*") {
    std::vector<LinkId> out;
    for (const auto& l : all) {
      if (l.kind == lk) out.push_back(l);
    }
    if (out.empty()) fail(n, path, "'" + s + "' selects no link (the scenario has no " + kind + " links)");
    return out;
  }
  auto agent_id = [&](const std::string& t) {
    long long v = 0;
    std::from_chars(t.data(), t.data() + t.size(), v);
    if (v < 1 || v > N) fail(n, path, "'" + s + "': agent " + t + " does not exist (agents are 1.." + std::to_string(N) + ")");
    return static_cast<int>(v);
  };
  std::smatch a;
  LinkId link;
  link.kind = lk;
  if (lk == LinkKind::kEstimate) {
    if (!std::regex_match(spec, a, est_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = agent_id(a[1]);
    link.to = agent_id(a[2]);
    if (link.from == link.to || !(sc.topology.adjacency(link.to - 1, link.from - 1) > 0.0)) {
      fail(n, path, "'" + s + "' is not a link: agent " + std::to_string(link.to) + " does not receive from agent " +
                        std::to_string(link.from) + " (a_" + std::to_string(link.to) + std::to_string(link.from) + " = 0)");
    }
  } else if (lk == LinkKind::kMeasurement) {
    if (!std::regex_match(spec, a, meas_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = node_id_plant;
    link.to = agent_id(a[1]);
  } else {
    if (!std::regex_match(spec, a, act_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = agent_id(a[1]);
    link.to = node_id_plant;
    link.channel = std::stoi(a[2]);
    if (std::find(all.begin(), all.end(), link) == all.end()) {
      fail(n, path, "'" + s + "' is not a link: agent " + std::to_string(link.from) + " declares no actuation of input channel " +
                        std::to_string(link.channel));
    }
  }
  return {link};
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
    fail(n, path, "expression '" + expr + "' does not parse: " + std::string(e.GetMsg()) +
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

/// The per-kind keys of an attack (besides name, kind, links, channels).
const std::map<std::string, std::vector<std::string>>& attack_keys() {
  static const std::map<std::string, std::vector<std::string>> keys{
      {"dos", {"intervals", "from", "random", "periodic", "probability"}},
      {"fdi", {"intervals", "from", "bias", "signal", "scale", "value"}},
      {"sparse", {"intervals", "from", "signal"}},
      {"replay", {"record", "play_at"}},
      {"actuator_fault", {"from", "delta"}},
      {"delay", {"intervals", "from", "steps"}},
  };
  return keys;
}

void parse_attacks(const Node* n, Scenario& sc) {
  if (n == nullptr) return;
  const Node& list = seq(*n, "attacks", true);
  const std::vector<LinkId> all = sc.links();
  std::map<std::string, size_t> names;
  std::string kinds_text;
  for (const auto& k : attack_kinds()) kinds_text += (kinds_text.empty() ? "" : ", ") + k;
  for (size_t k = 0; k < list.items.size(); ++k) {
    const std::string ap = index("attacks", k);
    const Node& item = list.items[k];
    if (!item.is_map()) fail(item, ap, "expected a map, got " + item.describe());
    // The kind decides which keys are allowed, so read it first.
    const Node* kind_node = item.find("kind");
    if (kind_node == nullptr) fail(item, child(ap, "kind"), "missing required key 'kind'");
    const std::string kind = nonempty_text(*kind_node, child(ap, "kind"));
    const auto kind_keys = attack_keys().find(kind);
    if (kind_keys == attack_keys().end())
      fail(*kind_node, child(ap, "kind"), "unknown attack kind '" + kind + "' (supported: " + kinds_text + ")");
    std::vector<std::string> allowed{"name", "kind", "links", "channels"};
    allowed.insert(allowed.end(), kind_keys->second.begin(), kind_keys->second.end());
    MapReader ar(item, ap, allowed);
    AttackSpec at;
    at.kind = kind;
    at.name = nonempty_text(ar.req("name"), ar.path("name"));
    if (auto it = names.find(at.name); it != names.end()) {
      fail(ar.req("name"), ar.path("name"), "duplicate attack name '" + at.name + "' (also attacks[" + std::to_string(it->second) + "])");
    }
    names[at.name] = k;

    // Links, and which kinds of link this attack may target.
    const Node& ln = seq(ar.req("links"), ar.path("links"));
    if (ln.items.empty()) fail(ln, ar.path("links"), "an attack needs at least one link selector");
    std::set<LinkId> links;
    for (size_t i = 0; i < ln.items.size(); ++i) {
      const std::string lp = index(ar.path("links"), i);
      for (const auto& l : resolve_selector(ln.items[i], lp, sc, all)) {
        if ((kind == "sparse") && l.kind != LinkKind::kMeasurement)
          fail(ln.items[i], lp, "a sparse sensor attack targets measurement links only, got '" + to_string(l) + "'");
        if (kind == "actuator_fault" && l.kind != LinkKind::kActuation)
          fail(ln.items[i], lp, "an actuator fault targets actuation links only, got '" + to_string(l) + "'");
        links.insert(l);
      }
    }
    at.links.assign(links.begin(), links.end());

    // Channels of the measurement links.
    if (const Node* cn = ar.opt("channels")) {
      const Node& cl = seq(*cn, ar.path("channels"));
      if (cl.items.empty()) fail(cl, ar.path("channels"), "give at least one channel, or leave 'channels' out for all");
      std::vector<const LinkId*> meas;
      for (const auto& l : at.links)
        if (l.kind == LinkKind::kMeasurement) meas.push_back(&l);
      if (meas.empty())
        fail(*cn, ar.path("channels"), "'channels' selects sensor channels, but the attack targets no measurement link");
      std::set<int> chans;
      for (size_t i = 0; i < cl.items.size(); ++i) {
        const std::string cp = index(ar.path("channels"), i);
        const long long c = integer(cl.items[i], cp);
        for (const LinkId* l : meas) {
          const int count = static_cast<int>(sc.plant.linear.sensors.at(static_cast<size_t>(l->to - 1)).channels.size());
          if (c < 0 || c >= count)
            fail(cl.items[i], cp, "channel " + std::to_string(c) + " out of range: the sensor of agent " +
                                      std::to_string(l->to) + " has channels 0.." + std::to_string(count - 1));
        }
        if (!chans.insert(static_cast<int>(c)).second) fail(cl.items[i], cp, "duplicate channel " + std::to_string(c));
      }
      at.channels.assign(chans.begin(), chans.end());
    } else if (kind == "sparse") {
      fail(item, ar.path("channels"), "missing required key 'channels' (a sparse attack acts on a fixed subset of channels)");
    }

    // Activation.
    const char* modes[] = {"intervals", "from", "random", "periodic"};
    int given = 0;
    for (const char* m : modes) given += ar.has(m) ? 1 : 0;
    if (given > 1) fail(item, ap, "give at most one of intervals, from, random, periodic (got " + std::to_string(given) + ")");
    if (const Node* v = ar.opt("intervals")) {
      at.activation.mode = ActivationSpec::Mode::kIntervals;
      at.dos.intervals = interval_list(*v, ar.path("intervals"));
    } else if (const Node* v = ar.opt("from")) {
      at.activation.mode = ActivationSpec::Mode::kFrom;
      at.activation.from = non_negative(*v, ar.path("from"));
    } else if (const Node* v = ar.opt("random")) {
      at.activation.mode = ActivationSpec::Mode::kRandom;
      const std::string rp = ar.path("random");
      MapReader rr(*v, rp, {"min_duration", "max_duration", "min_gap", "max_gap", "start", "end"});
      if (!v->is_map()) fail(*v, rp, "expected a map {min_duration, max_duration, min_gap, max_gap[, start, end]}");
      ActivationSpec& a = at.activation;
      a.min_duration = positive(rr.req("min_duration"), rr.path("min_duration"));
      a.max_duration = positive(rr.req("max_duration"), rr.path("max_duration"));
      if (a.max_duration < a.min_duration)
        fail(rr.req("max_duration"), rr.path("max_duration"), "must be >= min_duration " + fmt(a.min_duration));
      a.min_gap = positive(rr.req("min_gap"), rr.path("min_gap"));
      a.max_gap = positive(rr.req("max_gap"), rr.path("max_gap"));
      if (a.max_gap < a.min_gap) fail(rr.req("max_gap"), rr.path("max_gap"), "must be >= min_gap " + fmt(a.min_gap));
      if (const Node* s = rr.opt("start")) a.start = non_negative(*s, rr.path("start"));
      if (const Node* e = rr.opt("end")) {
        a.end = positive(*e, rr.path("end"));
        if (!(a.end > a.start)) fail(*e, rr.path("end"), "must be > start " + fmt(a.start));
      }
    } else if (const Node* v = ar.opt("periodic")) {
      at.activation.mode = ActivationSpec::Mode::kPeriodic;
      const std::string pp = ar.path("periodic");
      MapReader pr(*v, pp, {"period", "on_time", "phase", "start", "end"});
      if (!v->is_map()) fail(*v, pp, "expected a map {period, on_time[, phase, start, end]}");
      ActivationSpec& a = at.activation;
      a.period = positive(pr.req("period"), pr.path("period"));
      a.on = positive(pr.req("on_time"), pr.path("on_time"));
      if (!(a.on < a.period))
        fail(pr.req("on_time"), pr.path("on_time"), "must be < period " + fmt(a.period) + " (else the windows overlap)");
      if (const Node* s = pr.opt("phase")) {
        a.phase = non_negative(*s, pr.path("phase"));
        if (!(a.phase < a.period)) fail(*s, pr.path("phase"), "must be < period " + fmt(a.period));
      }
      if (const Node* s = pr.opt("start")) a.start = non_negative(*s, pr.path("start"));
      if (const Node* e = pr.opt("end")) {
        a.end = positive(*e, pr.path("end"));
        if (!(a.end > a.start)) fail(*e, pr.path("end"), "must be > start " + fmt(a.start));
      }
    } else if (kind == "dos" && !ar.has("probability")) {
      fail(item, ap, "a dos attack needs one of intervals, from, random, periodic (or probability for the whole run)");
    } else if (kind == "actuator_fault") {
      fail(item, ar.path("from"), "missing required key 'from' (the fault time T)");
    }

    // Per-kind parameters.
    if (kind == "dos") {
      if (const Node* v = ar.opt("probability")) {
        at.drop_probability = number(*v, ar.path("probability"));
        if (!(at.drop_probability > 0.0 && at.drop_probability <= 1.0))
          fail(*v, ar.path("probability"), "must be in (0, 1], got " + fmt(at.drop_probability));
      }
    } else if (kind == "fdi") {
      int count = 0;
      for (const char* m : {"bias", "signal", "scale", "value"}) count += ar.has(m) ? 1 : 0;
      if (count != 1)
        fail(item, ap, "an fdi attack needs exactly one of bias, signal, scale, value (got " + std::to_string(count) + ")");
      for (const char* m : {"bias", "scale", "value"}) {
        if (const Node* v = ar.opt(m)) {
          at.fdi_mode = m;
          at.fdi_value = number(*v, ar.path(m));
        }
      }
      if (const Node* v = ar.opt("signal")) {
        at.fdi_mode = "signal";
        at.signal = nonempty_text(*v, ar.path("signal"));
        check_expression(*v, ar.path("signal"), at.signal);
      }
    } else if (kind == "sparse") {
      const Node& v = ar.req("signal");
      at.fdi_mode = "signal";
      at.signal = nonempty_text(v, ar.path("signal"));
      check_expression(v, ar.path("signal"), at.signal);
    } else if (kind == "replay") {
      at.record = interval(ar.req("record"), ar.path("record"));
      const Node& pn = ar.req("play_at");
      at.play_at = non_negative(pn, ar.path("play_at"));
      if (at.play_at < at.record.second)
        fail(pn, ar.path("play_at"), "playback [" + fmt(at.play_at) + ", " + fmt(at.play_at + at.record.second - at.record.first) +
                                         ") overlaps the recording window [" + fmt(at.record.first) + ", " +
                                         fmt(at.record.second) + "); play_at must be >= " + fmt(at.record.second));
    } else if (kind == "actuator_fault") {
      const Node& dn = ar.req("delta");
      at.delta = number(dn, ar.path("delta"));
      if (at.delta == 0.0) fail(dn, ar.path("delta"), "must be non-zero (u -> delta * u; a lost actuator is a dos)");
    } else if (kind == "delay") {
      const Node& dn = ar.req("steps");
      const long long d = integer(dn, ar.path("steps"));
      if (d < 1 || d > 1000000) fail(dn, ar.path("steps"), "must be in 1..1000000, got " + std::to_string(d));
      at.delay_steps = static_cast<int>(d);
    }
    sc.attacks.push_back(std::move(at));
  }
}

/// `design:` of kind ch3_three_stage (Theorems 3.3.1, 3.4.1, 3.5.1) or
/// ch3_hinf_baseline (resbed/lmi/ch3_design.hpp).
void parse_ch3_design(const Node& n, Scenario& sc) {
  MapReader dr(n, "design", {"kind", "gamma", "gamma_n", "gamma_factor", "uncertainty", "decay", "M_inf", "margin",
                             "bound", "p_min", "varepsilon", "detector_bound", "M2"});
  DesignSpec d;
  Ch3DesignSpec& c = d.ch3;
  d.kind = nonempty_text(dr.req("kind"), dr.path("kind"));
  if (d.kind != "ch3_three_stage" && d.kind != "ch3_hinf_baseline")
    fail(dr.req("kind"), dr.path("kind"), "unknown design kind '" + d.kind + "' (supported: luenberger_decay, luenberger_hinf, ch3_three_stage, ch3_hinf_baseline)");
  if (sc.plant.model != "ch3_multi_disturbance")
    fail(dr.req("kind"), dr.path("kind"), "a " + d.kind + " design needs plant.model ch3_multi_disturbance");
  const std::string want = d.kind == "ch3_three_stage" ? "three_stage" : "hinf_baseline";
  for (const auto& a : sc.agents)
    if (a.estimator != want)
      fail(dr.req("kind"), dr.path("kind"), "a " + d.kind + " design needs " + want + " agents; agent " + std::to_string(a.id) + " runs '" + a.estimator + "'");
  if (const Node* v = dr.opt("gamma")) c.gamma = positive(*v, dr.path("gamma"));
  if (const Node* v = dr.opt("gamma_n")) c.gamma_n = positive(*v, dr.path("gamma_n"));
  if (const Node* v = dr.opt("gamma_factor")) {
    c.gamma_factor = number(*v, dr.path("gamma_factor"));
    if (!(c.gamma_factor >= 1.0)) fail(*v, dr.path("gamma_factor"), "must be >= 1, got " + fmt(c.gamma_factor));
  }
  if (const Node* v = dr.opt("uncertainty")) {
    c.uncertainty = nonempty_text(*v, dr.path("uncertainty"));
    if (c.uncertainty != "lipschitz" && c.uncertainty != "polytopic" && c.uncertainty != "nominal")
      fail(*v, dr.path("uncertainty"), "unknown uncertainty '" + c.uncertainty + "' (lipschitz, polytopic, nominal)");
  }
  if (const Node* v = dr.opt("decay")) c.decay = non_negative(*v, dr.path("decay"));
  const Eigen::Index nx = sc.plant.linear.A.rows();
  c.M_inf = dr.has("M_inf") ? matrix(*dr.opt("M_inf"), dr.path("M_inf"), -1, nx, "r x n_x")
                            : Eigen::MatrixXd(Eigen::MatrixXd::Ones(1, nx));
  if (const Node* v = dr.opt("margin")) d.margin = positive(*v, dr.path("margin"));
  if (const Node* v = dr.opt("p_min")) c.p_min = positive(*v, dr.path("p_min"));
  if (const Node* v = dr.opt("bound")) {
    d.bound = number(*v, dr.path("bound"));
    if (!(d.bound > c.p_min)) fail(*v, dr.path("bound"), "must be > p_min " + fmt(c.p_min) + ", got " + fmt(d.bound));
  }
  if (const Node* v = dr.opt("varepsilon")) c.varepsilon = positive(*v, dr.path("varepsilon"));
  c.detector_bound = d.bound;
  if (const Node* v = dr.opt("detector_bound")) {
    c.detector_bound = number(*v, dr.path("detector_bound"));
    if (!(c.detector_bound > c.p_min)) fail(*v, dr.path("detector_bound"), "must be > p_min " + fmt(c.p_min) + ", got " + fmt(c.detector_bound));
  }
  if (const Node* v = dr.opt("M2")) c.M2 = positive(*v, dr.path("M2"));
  sc.design = d;
}

/// `design:` an LMI design request. Kinds luenberger_decay / luenberger_hinf:
/// {kind, decay, margin, bound, design_L}; kind event_resilient (Theorem 4.5.1):
/// {kind, margin, bound, Theta, theta1_max, theta3_min, theta2, p_min, design_W,
/// rho, q, sigma, a1, varrho0_ratio, W}. Keys of the other kinds are unknown keys.
void parse_design(const Node* n, Scenario& sc) {
  if (n == nullptr) return;
  if (const Node* k = n->is_map() ? n->find("kind") : nullptr; k && k->is_scalar() && k->scalar.rfind("ch3_", 0) == 0) {
    parse_ch3_design(*n, sc);  // chapter 3 kinds
    return;
  }
  static const std::vector<std::string> luenberger_keys{"kind", "decay", "margin", "bound", "design_L"};
  static const std::vector<std::string> resilient_keys{"kind",     "margin", "bound", "Theta", "theta1_max",
                                                       "theta3_min", "theta2", "p_min", "design_W", "rho",
                                                       "q",        "sigma",  "a1",    "varrho0_ratio", "W"};
  const Node* kn = n->is_map() ? n->find("kind") : nullptr;
  const std::string k0 = kn && kn->is_scalar() ? kn->scalar : "";
  std::vector<std::string> allowed = k0 == "event_resilient" ? resilient_keys : luenberger_keys;
  if (k0 != "event_resilient" && k0 != "luenberger_decay" && k0 != "luenberger_hinf")
    for (const auto& key : resilient_keys)  // unknown kind: report the kind, not its keys
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) allowed.push_back(key);
  MapReader dr(*n, "design", allowed);
  DesignSpec d;
  d.kind = nonempty_text(dr.req("kind"), dr.path("kind"));
  if (d.kind != "luenberger_decay" && d.kind != "luenberger_hinf" && d.kind != "event_resilient")
    fail(dr.req("kind"), dr.path("kind"),
         "unknown design kind '" + d.kind + "' (supported: luenberger_decay, luenberger_hinf, event_resilient, ch3_three_stage, ch3_hinf_baseline)");
  if (const Node* v = dr.opt("margin")) d.margin = positive(*v, dr.path("margin"));
  if (d.kind == "event_resilient") {
    const LinearExosystemSpec& pl = sc.plant.linear;
    if (pl.F.cols() != 1)
      fail(dr.req("kind"), dr.path("kind"),
           "kind event_resilient needs plant.F of shape n_x x 1 (the deception input matrix of (4.1)), got " +
               shape(pl.F.rows(), pl.F.cols()));
    if (pl.disturbance_size() == 0)
      fail(dr.req("kind"), dr.path("kind"), "kind event_resilient needs an exosystem (n_d > 0)");
    const std::pair<const char*, double*> positives[] = {
        {"Theta", &d.Theta}, {"theta1_max", &d.theta1_max}, {"theta3_min", &d.theta3_min}, {"theta2", &d.theta2},
        {"p_min", &d.p_min}, {"rho", &d.rho},               {"sigma", &d.sigma},           {"a1", &d.a1}};
    for (const auto& [key, dst] : positives)
      if (const Node* v = dr.opt(key)) *dst = positive(*v, dr.path(key));
    if (const Node* v = dr.opt("q")) d.q = non_negative(*v, dr.path("q"));
    if (const Node* v = dr.opt("varrho0_ratio")) {
      d.varrho0_ratio = number(*v, dr.path("varrho0_ratio"));
      if (!(d.varrho0_ratio > 0.0 && d.varrho0_ratio < 1.0))
        fail(*v, dr.path("varrho0_ratio"), "must be in (0, 1) (0 < varrho_0 < varrho_1), got " + fmt(d.varrho0_ratio));
    }
    if (const Node* v = dr.opt("bound")) {
      d.bound = number(*v, dr.path("bound"));
      if (!(d.bound > d.p_min))
        fail(*v, dr.path("bound"), "must be > p_min " + fmt(d.p_min) + " (p_min I <= P_i <= bound I), got " + fmt(d.bound));
    } else if (d.bound = 10.0; !(d.bound > d.p_min)) {  // this kind's default bound
      fail(dr.req("p_min"), dr.path("p_min"), "must be < bound " + fmt(d.bound) + " (p_min I <= P_i <= bound I)");
    }
    if (const Node* v = dr.opt("design_W")) d.design_W = boolean(*v, dr.path("design_W"));
    const Node* wn = dr.opt("W");
    if (wn != nullptr && wn->is_null()) wn = nullptr;  // `W: null` (e.g. --set design.W=null) reads as absent
    if (d.design_W && wn != nullptr)
      fail(*wn, dr.path("W"), "must be absent with design_W: true (the W_i are then unknowns of the LMI)");
    const bool agents_have_W = std::all_of(sc.agents.begin(), sc.agents.end(),
                                           [](const AgentSpec& a) { return a.estimator == "event_resilient"; });
    if (!d.design_W && wn == nullptr && agents_have_W) {
      for (const AgentSpec& a : sc.agents) d.W.push_back(a.event_resilient.W);  // the agents' own W_i
    } else if (!d.design_W) {
      if (wn == nullptr)
        fail(dr.node(), dr.path("W"),
             "missing required key 'W' (one row W_i, 1 x m_i, per agent; or design_W: true; event_resilient agents "
             "give their own W)");
      const Node& ws = seq(*wn, dr.path("W"));
      const int N = sc.agent_count();
      if (static_cast<int>(ws.items.size()) != N)
        fail(ws, dr.path("W"), "expected one row W_i per agent (N = " + std::to_string(N) + "), got " +
                                   std::to_string(ws.items.size()));
      for (int i = 0; i < N; ++i) {
        const SensorSpec* s = nullptr;
        for (const auto& ss : pl.sensors)
          if (ss.agent == i + 1) s = &ss;
        const int mi = s ? s->output_size() : 0;
        const Eigen::VectorXd w = vector(ws.items[i], index(dr.path("W"), i), mi,
                                         "m_i = " + std::to_string(mi) + " sensor rows of agent " + std::to_string(i + 1));
        d.W.push_back(w.transpose());
      }
    }
    sc.design = d;
    return;
  }
  if (const Node* v = dr.opt("decay")) d.decay = non_negative(*v, dr.path("decay"));
  if (const Node* v = dr.opt("bound")) {
    d.bound = number(*v, dr.path("bound"));
    if (!(d.bound > 1.0)) fail(*v, dr.path("bound"), "must be > 1 (I <= P_i <= bound I), got " + fmt(d.bound));
  }
  if (const Node* v = dr.opt("design_L")) d.design_L = boolean(*v, dr.path("design_L"));
  for (const auto& a : sc.agents)
    if (a.estimator != "luenberger")
      fail(dr.req("kind"), dr.path("kind"), "a luenberger design needs luenberger agents; agent " + std::to_string(a.id) +
                                                " runs '" + a.estimator + "'");
  if (d.kind == "luenberger_hinf") {
    const bool aug = !sc.agents.empty() && sc.agents.front().luenberger.augmented;
    if (!aug || sc.plant.linear.disturbance_size() == 0)
      fail(dr.req("kind"), dr.path("kind"), "luenberger_hinf needs augmented estimators and an exosystem (n_d > 0)");
  }
  for (const auto& a : sc.agents)
    if (a.luenberger.augmented != sc.agents.front().luenberger.augmented)
      fail(dr.req("kind"), dr.path("kind"), "a luenberger design needs all agents to agree on luenberger.augmented");
  sc.design = d;
}

Scenario build(const Node& root, const std::string& source, bool gains_optional = false) {
  if (!root.is_map()) fail(root, "", "a scenario must be a YAML map of top-level keys, got " + root.describe());
  MapReader top(root, "", {"name", "description", "duration", "step", "seed", "plant", "topology", "agent_defaults",
                           "agents", "attacks", "recording", "lockstep", "metrics", "design"});
  Scenario sc;
  sc.source_file = source;
  sc.name = nonempty_text(top.req("name"), "name");
  if (const Node* d = top.opt("description")) sc.description = text(*d, "description");
  const Node& dn = top.req("duration");
  sc.duration = positive(dn, "duration");
  const Node& stn = top.req("step");
  sc.step = positive(stn, "step");
  if (sc.step > sc.duration) fail(stn, "step", "step " + fmt(sc.step) + " exceeds duration " + fmt(sc.duration));
  const double ratio = sc.duration / sc.step;
  const double k = std::round(ratio);
  if (std::abs(k * sc.step - sc.duration) > 1e-9 * sc.duration) {
    fail(dn, "duration", "duration " + fmt(sc.duration) + " is not a whole multiple of step " + fmt(sc.step) +
                             " (ratio " + fmt(ratio) + ")");
  }
  if (k + 1.0 > static_cast<double>(std::numeric_limits<uint32_t>::max())) {
    fail(dn, "duration", "too many steps (" + fmt(k) + "); at most 2^32 - 2");
  }
  sc.seed = unsigned64(top.req("seed"), "seed");

  sc.topology.adjacency = parse_topology(top.req("topology"));
  const int N = static_cast<int>(sc.topology.adjacency.rows());
  parse_plant(top.req("plant"), N, sc.plant);
  parse_agents(top.opt("agent_defaults"), top.req("agents"), sc.topology.adjacency, sc.plant, gains_optional, sc.agents);
  parse_attacks(top.opt("attacks"), sc);

  if (const Node* r = top.opt("recording")) {
    MapReader rr(*r, "recording", {"every"});
    if (const Node* e = rr.opt("every")) {
      const long long v = integer(*e, "recording.every");
      if (v < 1 || v > std::numeric_limits<int>::max()) fail(*e, "recording.every", "must be >= 1, got " + std::to_string(v));
      sc.recording.every = static_cast<int>(v);
    }
  }
  if (const Node* l = top.opt("lockstep")) {
    MapReader lr(*l, "lockstep", {"step_timeout", "discovery_timeout"});
    if (const Node* v = lr.opt("step_timeout")) sc.lockstep.step_timeout_s = positive(*v, "lockstep.step_timeout");
    if (const Node* v = lr.opt("discovery_timeout")) sc.lockstep.discovery_timeout_s = positive(*v, "lockstep.discovery_timeout");
  }
  if (const Node* m = top.opt("metrics")) {
    MapReader mr(*m, "metrics", {"windows"});
    if (const Node* w = mr.opt("windows")) {
      if (!w->is_map() && !w->is_null()) fail(*w, "metrics.windows", "expected a map {name: [start, end]}, got " + w->describe());
      for (size_t i = 0; i < w->keys.size(); ++i) {
        const std::string wp = child("metrics.windows", w->keys[i]);
        if (w->keys[i].empty()) fail(w->values[i], wp, "window name must not be empty");
        const auto iv = interval(w->values[i], wp);
        sc.metric_windows.push_back({w->keys[i], iv.first, iv.second});
      }
    }
  }
  parse_design(top.opt("design"), sc);
  return sc;
}

}  // namespace

// ------------------------------------------------------------------ public

std::string to_string(const LinkId& link) {
  switch (link.kind) {
    case LinkKind::kMeasurement: return "measurement:plant->" + std::to_string(link.to);
    case LinkKind::kEstimate: return "estimate:" + std::to_string(link.from) + "->" + std::to_string(link.to);
    case LinkKind::kActuation:
      return "actuation:" + std::to_string(link.from) + "->plant#" + std::to_string(link.channel);
  }
  return "?";
}

uint32_t Scenario::steps() const {
  if (!(step > 0.0)) return 0;
  return static_cast<uint32_t>(std::llround(duration / step)) + 1u;
}

std::vector<LinkId> Scenario::links() const {
  std::vector<LinkId> out;
  const Eigen::Index N = topology.adjacency.rows();
  for (const auto& a : agents) out.push_back({LinkKind::kMeasurement, node_id_plant, a.id, -1});
  for (Eigen::Index i = 0; i < N; ++i) {
    for (Eigen::Index j = 0; j < N; ++j) {
      if (i != j && topology.adjacency(i, j) > 0.0) {
        out.push_back({LinkKind::kEstimate, static_cast<int>(j + 1), static_cast<int>(i + 1), -1});
      }
    }
  }
  for (const auto& a : agents) {
    for (const auto& act : a.actuations) out.push_back({LinkKind::kActuation, a.id, node_id_plant, act.channel});
  }
  std::sort(out.begin(), out.end());
  return out;
}

int Scenario::estimator_size(int id) const {
  for (const auto& a : agents) {
    if (a.id == id && a.estimator == "hinf_baseline") return plant.linear.state_size();
    if (a.id == id && a.estimator == "three_stage") {
      // [xhat; dhat; fhat] (agents/three_stage_estimator.hpp)
      const Ch3SensorSpec& s = plant.linear.sensors.at(static_cast<size_t>(id - 1)).ch3;
      return plant.linear.state_size() + static_cast<int>(s.S.rows() + s.D2.cols());
    }
    if (a.id == id) {
      if (a.estimator == "event_resilient") return plant.linear.state_size() + plant.linear.disturbance_size();
      return plant.linear.state_size() + (a.luenberger.augmented ? plant.linear.disturbance_size() : 0);
    }
  }
  throw Error("Scenario::estimator_size: no agent " + std::to_string(id));
}

namespace scenario_detail {
std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

/// `gains_file: FILE` (a `resbed design` output, path relative to the
/// scenario's folder): each of its agents' gains (K, L, G, M, J, W, whichever
/// it has) replace those of agents[...].<section> of the agent with that id,
/// <section> being the file's `section:` (default luenberger). The nodes keep the
/// gains file as their origin, so shape errors point into it. The key is
/// consumed here; the resolved scenario carries the gains explicitly.
void apply_gains_file(Node& root, const std::string& scenario_path) {
  if (!root.is_map()) return;
  Node* gf = root.find("gains_file");
  if (gf == nullptr) return;
  if (!gf->is_scalar() || gf->scalar.empty())
    throw ScenarioError(gf->file, gf->line, "gains_file", "expected a file name, got " + gf->describe());
  // Relative to the folder of the file that names it (a base scenario's, under extends:).
  std::string gpath = gf->scalar;
  if (!gpath.empty() && gpath[0] != '/') gpath = folder_of(gf->file.empty() ? scenario_path : gf->file) + gpath;
  const Node g = parse_yaml_file(gpath);
  const Node* gagents = g.is_map() ? g.find("agents") : nullptr;
  if (gagents == nullptr || !gagents->is_seq())
    throw ScenarioError(gpath, g.line, "agents", "a gains file needs an 'agents' list (resbed design output)");
  Node* agents = root.find("agents");
  if (agents == nullptr || !agents->is_seq())
    throw ScenarioError(gf->file, gf->line, "gains_file", "the scenario has no 'agents' list to apply the gains to");
  // The estimator section the gains belong to (resbed design writes it; older files: luenberger).
  std::string section = "luenberger";
  if (const Node* sec = g.find("section")) {
    if (!sec->is_scalar() || (sec->scalar != "luenberger" && sec->scalar != "event_resilient" &&
                              sec->scalar != "three_stage" && sec->scalar != "hinf_baseline"))
      throw ScenarioError(gpath, sec->line, "section",
                          "expected luenberger, event_resilient, three_stage or hinf_baseline, got " + sec->describe());
    section = sec->scalar;
  }
  for (size_t k = 0; k < gagents->items.size(); ++k) {
    const Node& ga = gagents->items[k];
    const std::string gp = "agents[" + std::to_string(k) + "]";
    const Node* id = ga.is_map() ? ga.find("id") : nullptr;
    if (id == nullptr || !id->is_scalar()) throw ScenarioError(gpath, ga.line, gp + ".id", "missing agent id");
    Node* target = nullptr;
    for (auto& a : agents->items)
      if (const Node* aid = a.is_map() ? a.find("id") : nullptr; aid && aid->is_scalar() && aid->scalar == id->scalar)
        target = &a;
    if (target == nullptr)
      throw ScenarioError(gpath, id->line, gp + ".id", "agent " + id->scalar + " is not an agent of the scenario");
    Node* lu = target->find(section);
    if (lu == nullptr) {
      target->keys.push_back(section);
      Node m;
      m.kind = Node::Kind::kMap;
      m.file = gpath;
      m.line = ga.line;
      target->values.push_back(m);
      lu = &target->values.back();
    }
    if (!lu->is_map()) continue;  // build() reports it
    for (const char* gain : {"K", "L", "G", "M", "J", "W", "Kn", "Mn", "threshold", "epsilon"}) {
      const Node* v = ga.find(gain);
      if (v == nullptr) continue;
      if (Node* old = lu->find(gain)) {
        *old = *v;
      } else {
        lu->keys.push_back(gain);
        lu->values.push_back(*v);
      }
    }
  }
  for (size_t i = 0; i < root.keys.size(); ++i)
    if (root.keys[i] == "gains_file") {
      root.keys.erase(root.keys.begin() + static_cast<long>(i));
      root.values.erase(root.values.begin() + static_cast<long>(i));
      break;
    }
}

/// `extends: BASE` (path relative to the extending file's folder): the file
/// is deep-merged over BASE (itself possibly extending another file). Maps
/// merge key by key; any other value (lists, scalars) replaces the base's.
Node resolve_extends(Node root, const std::string& path, std::vector<std::string>& chain) {
  if (!root.is_map()) return root;
  const Node* ext = root.find("extends");
  if (ext == nullptr) return root;
  if (!ext->is_scalar() || ext->scalar.empty())
    throw ScenarioError(ext->file, ext->line, "extends", "expected a scenario file name, got " + ext->describe());
  const std::string base_path = ext->scalar[0] == '/' ? ext->scalar : folder_of(path) + ext->scalar;
  const std::string canonical = std::filesystem::weakly_canonical(base_path).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end()) {
    std::string cycle;
    for (const auto& c : chain) cycle += c + " -> ";
    throw ScenarioError(ext->file, ext->line, "extends", "cyclic extends: " + cycle + canonical);
  }
  if (!std::filesystem::is_regular_file(base_path))
    throw ScenarioError(ext->file, ext->line, "extends", "no such scenario file '" + base_path + "'");
  chain.push_back(canonical);
  Node base = resolve_extends(parse_yaml_file(base_path), base_path, chain);
  for (size_t i = 0; i < root.keys.size(); ++i)
    if (root.keys[i] == "extends") {
      root.keys.erase(root.keys.begin() + static_cast<long>(i));
      root.values.erase(root.values.begin() + static_cast<long>(i));
      break;
    }
  if (!base.is_map()) throw ScenarioError(base_path, base.line, "", "the extended scenario must be a map, got " + base.describe());
  return deep_merge(base, root);
}

/// The scenario tree with extends: resolved and the overrides applied (gains_file: still a key).
Node merged_tree(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> chain{std::filesystem::weakly_canonical(path).string()};
  Node root = resolve_extends(parse_yaml_file(path), path, chain);
  for (const auto& o : overrides) {
    if (!root.is_map() && !root.is_null()) break;  // build() reports the bad root
    apply_override(root, o);
  }
  return root;
}

Node load_tree(const std::string& path, const std::vector<std::string>& overrides) {
  Node root = merged_tree(path, overrides);
  apply_gains_file(root, path);
  return root;
}
}  // namespace scenario_detail

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return build(scenario_detail::load_tree(path, overrides), path);
}

std::optional<std::string> missing_gains_file(const std::string& path, const std::vector<std::string>& overrides) {
  const Node root = scenario_detail::merged_tree(path, overrides);
  const Node* gf = root.is_map() ? root.find("gains_file") : nullptr;
  if (gf == nullptr || !gf->is_scalar() || gf->scalar.empty()) return std::nullopt;
  const std::string gpath =
      gf->scalar[0] == '/' ? gf->scalar : scenario_detail::folder_of(gf->file.empty() ? path : gf->file) + gf->scalar;
  if (std::filesystem::exists(gpath)) return std::nullopt;
  return gpath;
}

Scenario load_scenario_for_design(const std::string& path, const std::vector<std::string>& overrides) {
  Node root = scenario_detail::merged_tree(path, overrides);
  if (root.is_map())
    for (size_t i = 0; i < root.keys.size(); ++i)
      if (root.keys[i] == "gains_file") {
        root.keys.erase(root.keys.begin() + static_cast<long>(i));
        root.values.erase(root.values.begin() + static_cast<long>(i));
        break;
      }
  return build(root, path, /*gains_optional=*/true);
}

std::string resolved_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides) {
  const Scenario sc = load_scenario(path, overrides);
  std::string out = "# resolved scenario (canonical form, every default explicit)\n# source: " + path + "\n";
  for (const auto& o : overrides) out += "# --set " + o + "\n";
  return out + scenario_to_yaml(sc);
}

}  // namespace resbed
