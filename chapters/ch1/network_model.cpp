// The Luenberger design's network model of a scenario. See network_model.hpp.
#include "chapters/ch1/network_model.hpp"

#include "agents/luenberger/luenberger_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/errors.hpp"

namespace resbed::lmi {

NetworkEstimatorModel network_model(const Scenario& sc) {
  if (sc.plant.model != "linear_exosystem") throw Error("design: the plant model must be linear_exosystem");
  if (sc.agents.empty()) throw Error("design: the scenario has no agents");
  const LinearExosystemSpec& pl = sc.plant.as<LinearExosystemSpec>();
  const bool aug = sc.agents.front().algorithm == "luenberger" && sc.agents.front().as<LuenbergerSpec>().augmented;
  for (const auto& a : sc.agents) {
    if (a.algorithm != "luenberger") throw Error("design: agent " + std::to_string(a.id) + " is not a luenberger agent");
    if (a.as<LuenbergerSpec>().augmented != aug) throw Error("design: agents disagree on luenberger.augmented");
  }
  const int nx = pl.state_size(), nd = pl.disturbance_size();
  const int n = aug ? nx + nd : nx;
  NetworkEstimatorModel m;
  m.A = Eigen::MatrixXd::Zero(n, n);
  m.A.topLeftCorner(nx, nx) = pl.A;
  if (aug && nd > 0) {
    m.A.topRightCorner(nx, nd) = pl.B;
    m.A.bottomRightCorner(nd, nd) = pl.S;
  }
  m.noise_input = Eigen::MatrixXd::Zero(n, aug ? nd : 0);
  if (aug && nd > 0) m.noise_input.bottomRows(nd).setIdentity();
  m.adjacency = sc.topology.adjacency;
  for (const auto& a : sc.agents) {
    const SensorSpec* s = nullptr;
    for (const auto& ss : pl.sensors)
      if (ss.agent == a.id) s = &ss;
    if (!s) throw Error("design: agent " + std::to_string(a.id) + " has no sensor");
    Eigen::MatrixXd Ci(s->output_size(), n);
    int r = 0;
    for (const auto& ch : s->channels) {
      const int mr = static_cast<int>(ch.C.rows());
      Ci.block(r, 0, mr, nx) = ch.C;
      if (aug && nd > 0) Ci.block(r, nx, mr, nd) = ch.D;
      r += mr;
    }
    m.ids.push_back(a.id);
    m.C.push_back(Ci);
    std::map<int, Eigen::MatrixXd> Lf;
    const int N = static_cast<int>(sc.agents.size());
    for (int j = 1; j <= N; ++j) {
      if (m.adjacency(a.id - 1, j - 1) <= 0) continue;
      const LuenbergerSpec& ls = a.as<LuenbergerSpec>();
      auto over = ls.L_per_neighbour.find(j);
      Eigen::MatrixXd L = over != ls.L_per_neighbour.end() ? over->second : ls.L;
      if (L.size() == 0) L = Eigen::MatrixXd::Zero(n, n);
      Lf[j] = L;
    }
    m.L_fixed.push_back(std::move(Lf));
  }
  return m;
}

}  // namespace resbed::lmi
