/// @file ch3_plant_kind.cpp
/// Plant kind `ch3_multi_disturbance` (chapter 3, ch3_plant_spec.hpp): keys,
/// parse, canonical YAML, descriptor and model.
#include <algorithm>
#include <map>

#include "chapters/ch3/ch3_multi_disturbance_model.hpp"
#include "chapters/ch3/kinds.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"

namespace resbed {

int Ch3PlantSpec::disturbance_size() const {
  int nd = 0;
  for (const Ch3SensorSpec& s : sensors) nd += static_cast<int>(s.S.rows());
  return nd;
}

const Ch3SensorSpec& Ch3PlantSpec::sensor(int agent) const {
  for (const Ch3SensorSpec& s : sensors)
    if (s.agent == agent) return s;
  throw Error("ch3_multi_disturbance plant: no sensor for agent " + std::to_string(agent));
}

namespace ch3 {

namespace {

using namespace spec;

Ch3PlantSpec parse(const MapReader& p, const PlantParseContext& ctx) {
  const int N = ctx.agent_count;
  Ch3PlantSpec c;
  const Node& an = p.req("A");
  c.A = matrix(an, p.path("A"));
  if (c.A.rows() == 0 || c.A.rows() != c.A.cols())
    fail(an, p.path("A"), "expected a square n_x x n_x matrix with n_x >= 1, got " + shape(c.A.rows(), c.A.cols()));
  const Eigen::Index nx = c.A.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx);
  c.Bw = matrix(p.req("Bw"), p.path("Bw"), nx, -1, "n_x x n_w" + nxs);
  c.g_gain = p.number_or("g_gain", c.g_gain);
  c.h_gain = p.number_or("h_gain", c.h_gain);
  c.omega = p.non_negative_or("omega", c.omega);
  c.w_bound = p.non_negative_or("w_bound", c.w_bound);
  c.v_bound = p.non_negative_or("v_bound", c.v_bound);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(nx, nx);
  c.G = p.matrix_or("G", nx, nx, "n_x x n_x" + nxs, I);
  c.U1 = p.matrix_or("U1", nx, nx, "n_x x n_x" + nxs, Eigen::MatrixXd(std::abs(c.g_gain) * I));
  c.U2 = p.matrix_or("U2", nx, nx, "n_x x n_x" + nxs, Eigen::MatrixXd(std::abs(c.h_gain) * I));
  c.x0 = vector(p.req("x0"), p.path("x0"), nx, "n_x");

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
    Ch3SensorSpec k;
    const Node& an2 = sr.req("agent");
    const long long id = integer(an2, sr.path("agent"));
    if (id < 1 || id > N) fail(an2, sr.path("agent"), "agent id must be in 1.." + std::to_string(N) + ", got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end())
      fail(an2, sr.path("agent"), "duplicate sensor for agent " + std::to_string(id) + " (also plant.sensors[" + std::to_string(it->second) + "])");
    seen[static_cast<int>(id)] = s;
    k.agent = static_cast<int>(id);
    k.C = matrix(sr.req("C"), sr.path("C"), -1, nx, "m x n_x" + nxs);
    if (k.C.rows() == 0) fail(sr.req("C"), sr.path("C"), "a sensor needs at least one row");
    const Eigen::Index m = k.C.rows();
    const std::string ms = " with m = " + std::to_string(m) + " (rows of C)";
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
    c.sensors.push_back(std::move(k));
  }
  std::sort(c.sensors.begin(), c.sensors.end(), [](const Ch3SensorSpec& a, const Ch3SensorSpec& b) { return a.agent < b.agent; });
  return c;
}

void write(Writer& w, const Ch3PlantSpec& c) {
  w.matrix("A", c.A);
  w.matrix("Bw", c.Bw);
  w.matrix("G", c.G);
  w.matrix("U1", c.U1);
  w.matrix("U2", c.U2);
  w.number("g_gain", c.g_gain);
  w.number("h_gain", c.h_gain);
  w.number("omega", c.omega);
  w.number("w_bound", c.w_bound);
  w.number("v_bound", c.v_bound);
  w.vector("x0", c.x0);
  w.key("sensors");
  w.begin_seq();
  for (const auto& s : c.sensors) {
    w.begin_map();
    w.integer("agent", s.agent);
    w.matrix("C", s.C);
    w.matrix("H", s.H);
    w.matrix("Dv", s.Dv);
    w.matrix("D1", s.D1);
    w.matrix("D2", s.D2);
    w.matrix("S", s.S);
    w.vector("d0", s.d0);
    w.end_map();
  }
  w.end_seq();
}

PlantDescriptor describe(const Ch3PlantSpec& c) {
  PlantDescriptor d;
  for (int i = 1; i <= c.state_size(); ++i) d.state_names.push_back("x" + std::to_string(i));
  for (int i = 1; i <= c.disturbance_size(); ++i) d.state_names.push_back("d" + std::to_string(i));
  d.compared_state_size = c.state_size();
  for (const Ch3SensorSpec& s : c.sensors) d.sensors.push_back({s.agent, {static_cast<int>(s.C.rows())}});
  // w uniform in the ball ||w|| <= beta_1, held per step (drawn by the plant node).
  d.noise.kind = c.w_bound > 0 && c.Bw.cols() > 0 ? "uniform_ball" : "none";
  d.noise.bound_sq = d.noise.kind == "none" ? 0.0 : c.w_bound * c.w_bound;
  d.derived_seeds = {"plant.measurement_noise"};
  return d;
}

}  // namespace

void register_plant(Registry& registry) {
  registry.add_plant(PlantKind<Ch3PlantSpec>{
      "ch3_multi_disturbance",
      "x' = A x + G g(x,t) + Bw w, y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i, d_i' = S_i d_i (chapter 3)",
      {"A", "Bw", "G", "U1", "U2", "g_gain", "h_gain", "omega", "w_bound", "v_bound", "x0", "sensors"},
      parse,
      write,
      describe,
      [](const Ch3PlantSpec& spec, const PlantSetup& setup) {
        return std::make_shared<Ch3MultiDisturbanceModel>(spec, setup.step,
                                                          derive_seed(setup.root_seed, "plant.measurement_noise"));
      },
  });
}

}  // namespace ch3
}  // namespace resbed
