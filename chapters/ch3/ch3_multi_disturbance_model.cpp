/// @file ch3_multi_disturbance_model.cpp
#include "chapters/ch3/ch3_multi_disturbance_model.hpp"

#include <cmath>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed {

Ch3MultiDisturbanceModel::Ch3MultiDisturbanceModel(const Ch3PlantSpec& c, double step, uint64_t noise_seed)
    : step_(step), seed_(noise_seed) {
  nx_ = c.state_size();
  nd_ = c.disturbance_size();
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw Error("Ch3MultiDisturbanceModel: " + what);
  };
  require(nx_ >= 1 && c.A.cols() == nx_, "A must be square and non-empty");
  require(c.x0.size() == nx_, "x0 has the wrong size");
  require(c.Bw.rows() == nx_ && c.G.rows() == nx_ && c.G.cols() == nx_, "Bw or G has the wrong shape");
  require(step > 0, "step must be > 0");
  A_ = c.A;
  Bw_ = c.Bw;
  G_ = c.G;
  g_gain_ = c.g_gain;
  h_gain_ = c.h_gain;
  omega_ = c.omega;
  v_bound_ = c.v_bound;
  // The stacked exosystem d = [d_1; ...; d_N]: S = diag(S_i), and sensor i's
  // D1_i acts on d_i's columns of d.
  S_ = Eigen::MatrixXd::Zero(nd_, nd_);
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(nd_);
  Eigen::Index o = 0;
  for (const Ch3SensorSpec& s : c.sensors) {
    const Eigen::Index pi = s.S.rows();
    const Eigen::Index m = s.C.rows();
    require(s.S.cols() == pi && s.d0.size() == pi && s.D1.rows() == m && s.D1.cols() == pi,
            "sensor " + std::to_string(s.agent) + ": S, d0 or D1 has the wrong shape");
    require(s.C.cols() == nx_ && s.H.rows() == m && s.H.cols() == nx_ && s.Dv.rows() == m,
            "sensor " + std::to_string(s.agent) + ": C, H or Dv has the wrong shape");
    S_.block(o, o, pi, pi) = s.S;
    d0.segment(o, pi) = s.d0;
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(m, nd_);
    D.middleCols(o, pi) = s.D1;
    sensors_[s.agent] = Sensor{s.C, D, s.H, s.Dv};
    o += pi;
  }
  z0_.resize(nx_ + nd_);
  z0_ << c.x0, d0;
}

std::vector<std::string> Ch3MultiDisturbanceModel::state_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= nx_; ++i) names.push_back("x" + std::to_string(i));
  for (int i = 1; i <= nd_; ++i) names.push_back("d" + std::to_string(i));
  return names;
}

Eigen::VectorXd Ch3MultiDisturbanceModel::initial_state() const { return z0_; }

void Ch3MultiDisturbanceModel::derivatives(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& u,
                                           const Eigen::VectorXd& w, Eigen::VectorXd& zdot) const {
  if (z.size() != nx_ + nd_ || u.size() != 0 || w.size() != Bw_.cols())
    throw Error("Ch3MultiDisturbanceModel::derivatives: wrong sizes");
  zdot.resize(nx_ + nd_);
  const auto x = z.head(nx_);
  zdot.head(nx_) = A_ * x + (g_gain_ * std::sin(omega_ * t)) * (G_ * x) + Bw_ * w;
  zdot.tail(nd_) = S_ * z.tail(nd_);
}

std::vector<int> Ch3MultiDisturbanceModel::sensor_ids() const {
  std::vector<int> ids;
  for (const auto& [id, s] : sensors_) ids.push_back(id);
  return ids;
}

const Ch3MultiDisturbanceModel::Sensor& Ch3MultiDisturbanceModel::sensor(int id) const {
  auto it = sensors_.find(id);
  if (it == sensors_.end()) throw Error("Ch3MultiDisturbanceModel: no sensor of agent " + std::to_string(id));
  return it->second;
}

std::vector<int> Ch3MultiDisturbanceModel::channel_sizes(int id) const {
  return {static_cast<int>(sensor(id).C.rows())};
}

Eigen::VectorXd Ch3MultiDisturbanceModel::measurement_noise(int id, int64_t k) const {
  const Sensor& s = sensor(id);
  Rng rng(derive_seed(seed_, "v" + std::to_string(id) + "@" + std::to_string(k)));
  Eigen::VectorXd v(s.Dv.cols());
  for (Eigen::Index r = 0; r < v.size(); ++r) v(r) = v_bound_ * (2.0 * rng.uniform01() - 1.0);
  return v;
}

Eigen::VectorXd Ch3MultiDisturbanceModel::measure(double t, const Eigen::VectorXd& z, int id, int channel) const {
  if (channel != 0) throw Error("Ch3MultiDisturbanceModel: sensor " + std::to_string(id) + " has one channel only");
  if (z.size() != nx_ + nd_) throw Error("Ch3MultiDisturbanceModel::measure: wrong state size");
  const Sensor& s = sensor(id);
  const auto x = z.head(nx_);
  const int64_t k = std::llround(t / step_);
  return s.C * x + s.D * z.tail(nd_) + (h_gain_ * std::sin(omega_ * t)) * (s.H * x) + s.Dv * measurement_noise(id, k);
}

}  // namespace resbed
