/// @file ch3_plant_kind.cpp
/// Plant kind `ch3_multi_disturbance` (chapter 3, ch3_plant_spec.hpp): its
/// field list, descriptor and model.
#include <cmath>

#include "chapters/ch3/ch3_multi_disturbance_model.hpp"
#include "chapters/ch3/kinds.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"
#include "resbed/spec/per_agent_list.hpp"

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

using spec::Archive;
using spec::field;

/// Sensor i of (3.2); `nv`: n_v of the first sensor (-1 before it), which every other one shares.
void sensor_fields(Archive& a, Ch3SensorSpec& k, Eigen::Index nx, Eigen::Index& nv) {
  const std::string nxs = " with n_x = " + std::to_string(nx);
  a.visit("C", k.C, field("C_i of (3.2)").required().shape(-1, nx, "m x n_x" + nxs));
  a.check(k.C.rows() > 0, "C", "a sensor needs at least one row");
  const Eigen::Index m = k.C.rows();
  const std::string ms = " with m = " + std::to_string(m) + " (rows of C)";
  a.visit("H", k.H, field("H_i of (3.2)").required().shape(m, nx, "m x n_x" + ms + nxs));
  a.visit("Dv", k.Dv, field("D_i of (3.2), on the noise v_i").required().shape(m, nv, "m x n_v" + ms + (nv >= 0 ? ", n_v of the first sensor" : "")));
  nv = k.Dv.cols();
  a.visit("S", k.S, field("S_i of (3.5): d_i' = S_i d_i").required());
  a.check(k.S.rows() == k.S.cols(), "S", "expected a square p_i x p_i matrix, got " + spec::shape(k.S.rows(), k.S.cols()));
  const Eigen::Index pi = k.S.rows();
  a.visit("D1", k.D1, field("D_1^i of (3.2), on d_i").required().shape(m, pi, "m x p_i" + ms + ", p_i = " + std::to_string(pi) + " (size of S)"));
  a.visit("D2", k.D2, field("D_2^i of (3.2), on the attack f_i (model knowledge of the estimators)").required().shape(m, -1, "m x n_f" + ms));
  a.visit("d0", k.d0, field("d_i(0)").required().entries(pi, "p_i = " + std::to_string(pi)));
}

void ch3_plant_fields(Archive& a, Ch3PlantSpec& c, const PlantParseContext& ctx) {
  a.visit("A", c.A, field("A of (3.1)").required());
  a.check(c.A.rows() > 0 && c.A.rows() == c.A.cols(), "A",
          "expected a square n_x x n_x matrix with n_x >= 1, got " + spec::shape(c.A.rows(), c.A.cols()));
  const Eigen::Index nx = c.A.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx);
  a.visit("Bw", c.Bw, field("B of (3.1), on the disturbance w").required().shape(nx, -1, "n_x x n_w" + nxs));
  a.visit("g_gain", c.g_gain, field("g(x,t) = g_gain sin(omega t) x"));
  a.visit("h_gain", c.h_gain, field("h(x,t) = h_gain sin(omega t) x"));
  a.visit("omega", c.omega, field("omega of g and h [rad/s]").non_negative());
  a.visit("w_bound", c.w_bound, field("beta_1: ||w|| <= w_bound").non_negative());
  a.visit("v_bound", c.v_bound, field("beta_2: v_i uniform in [-v_bound, v_bound]^n_v").non_negative());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(nx, nx);
  if (a.reading()) c.G = I, c.U1 = std::abs(c.g_gain) * I, c.U2 = std::abs(c.h_gain) * I;
  a.visit("G", c.G, field("G of (3.1) (default I)").shape(nx, nx, "n_x x n_x" + nxs));
  a.visit("U1", c.U1, field("Lipschitz matrix of g (default |g_gain| I)").shape(nx, nx, "n_x x n_x" + nxs));
  a.visit("U2", c.U2, field("Lipschitz matrix of h (default |h_gain| I)").shape(nx, nx, "n_x x n_x" + nxs));
  a.visit("x0", c.x0, field("x(0)").required().entries(nx, "n_x"));
  Eigen::Index nv = -1;
  spec::visit_per_agent(a, "sensors", c.sensors, ctx.agent_count, "sensor",
                        [&](Archive& a, Ch3SensorSpec& k) { sensor_fields(a, k, nx, nv); },
                        field("one sensor per agent"));
}

PlantDescriptor ch3_plant_describe(const Ch3PlantSpec& c) {
  PlantDescriptor d;
  for (int i = 1; i <= c.state_size(); ++i) d.state_names.push_back("x" + std::to_string(i));
  for (int i = 1; i <= c.disturbance_size(); ++i) d.state_names.push_back("d" + std::to_string(i));
  d.compared_state_size = c.state_size();
  for (const Ch3SensorSpec& s : c.sensors) d.sensors.push_back({s.agent, {static_cast<int>(s.C.rows())}});
  // w uniform in the ball ||w|| <= beta_1, held per step (drawn by the plant node).
  if (c.w_bound > 0 && c.Bw.cols() > 0) d.noise = {NoiseSpec::Kind::kUniformBall, c.w_bound * c.w_bound};
  d.derived_seeds = {"plant.measurement_noise"};
  return d;
}

}  // namespace

void register_plant(Registry& registry) {
  PlantKind<Ch3PlantSpec> kind;
  kind.name = "ch3_multi_disturbance";
  kind.summary = "x' = A x + G g(x,t) + Bw w, y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i, d_i' = S_i d_i (chapter 3)";
  kind.fields = ch3_plant_fields;
  kind.describe = ch3_plant_describe;
  kind.make_model = [](const Ch3PlantSpec& spec, const PlantSetup& setup) {
    return std::make_shared<Ch3MultiDisturbanceModel>(spec, setup.step,
                                                      derive_seed(setup.root_seed, "plant.measurement_noise"));
  };
  registry.add_plant(std::move(kind));
}

}  // namespace ch3
}  // namespace resbed
