/// @file luenberger_estimator.cpp
#include "agents/luenberger/luenberger_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/matrix_shape.hpp"

namespace resbed {

int LuenbergerEstimator::model_size(const LinearExosystemSpec& plant, const LuenbergerSpec& spec) {
  return static_cast<int>(plant.A.rows() + (spec.augmented ? std::max(plant.S.rows(), plant.B.cols()) : 0));
}

LuenbergerEstimator::LuenbergerEstimator(const LinearExosystemSpec& plant, const LuenbergerSpec& spec,
                                         const AgentSetup& setup)
    : SampledAgent(setup, model_size(plant, spec), "LuenbergerEstimator(agent " + std::to_string(setup.id) + ")") {
  const std::string who = "LuenbergerEstimator(agent " + std::to_string(setup.id) + "): ";
  if (!std::isfinite(setup.step)) throw Error(who + "step h must be > 0");
  const Eigen::Index nx = plant.A.rows();
  if (nx < 1 || plant.A.cols() != nx) throw Error(who + "A must be square, got " + dims(plant.A));
  const Eigen::Index nd = spec.augmented ? std::max(plant.S.rows(), plant.B.cols()) : 0;

  const SensorSpec* sensor = nullptr;
  for (const SensorSpec& s : plant.sensors)
    if (s.agent == setup.id) sensor = &s;
  if (sensor == nullptr || sensor->channels.empty()) throw Error(who + "the agent has no sensor");

  n_ = static_cast<int>(nx + nd);
  A_ = Eigen::MatrixXd::Zero(n_, n_);
  A_.topLeftCorner(nx, nx) = plant.A;
  if (nd > 0) {
    if (plant.B.rows() != nx || plant.B.cols() != nd || plant.S.rows() != nd || plant.S.cols() != nd)
      throw Error(who + "B " + dims(plant.B) + " / S " + dims(plant.S) + " do not fit n_x = " +
                  std::to_string(nx));
    A_.topRightCorner(nx, nd) = plant.B;
    A_.bottomRightCorner(nd, nd) = plant.S;
  }
  for (const ChannelSpec& c : sensor->channels) m_ += static_cast<int>(c.C.rows());
  if (measurement_size() != m_)
    throw Error(who + "the sensor has " + std::to_string(m_) + " rows, the agent's channels " +
                std::to_string(measurement_size()));
  C_ = Eigen::MatrixXd::Zero(m_, n_);
  Eigen::Index row = 0;
  for (const ChannelSpec& c : sensor->channels) {
    const Eigen::Index r = c.C.rows();
    if (c.C.cols() != nx) throw Error(who + "channel C " + dims(c.C) + " needs " + std::to_string(nx) + " columns");
    C_.block(row, 0, r, nx) = c.C;
    if (nd > 0) {
      if (c.D.rows() != r || c.D.cols() != nd)
        throw Error(who + "channel D " + dims(c.D) + " must be " + std::to_string(r) + "x" + std::to_string(nd));
      C_.block(row, nx, r, nd) = c.D;
    }
    row += r;
  }

  K_ = spec.K;
  if (K_.rows() != n_ || K_.cols() != m_)
    throw Error(who + "K is " + dims(K_) + ", expected " + std::to_string(n_) + "x" + std::to_string(m_));
  for (const auto& [j, nb] : neighbours()) {
    auto over = spec.L_per_neighbour.find(j);
    const Eigen::MatrixXd& L = over != spec.L_per_neighbour.end() ? over->second : spec.L;
    if (L.rows() != n_ || L.cols() != n_)
      throw Error(who + "L for neighbour " + std::to_string(j) + " is " + dims(L) + ", expected " +
                  std::to_string(n_) + "x" + std::to_string(n_));
    L_[j] = L;
  }
  for (const auto& [j, L] : spec.L_per_neighbour)
    if (L_.count(j) == 0) throw Error(who + "L_per_neighbour names " + std::to_string(j) + ", not a neighbour");

  if (spec.z0.size() == 0) {
    z_ = Eigen::VectorXd::Zero(n_);
  } else if (spec.z0.size() == n_) {
    z_ = spec.z0;
  } else {
    throw Error(who + "z0 has " + std::to_string(spec.z0.size()) + " entries, expected " + std::to_string(n_));
  }
  if (!A_.allFinite() || !C_.allFinite() || !K_.allFinite() || !z_.allFinite())
    throw Error(who + "non-finite matrix entries");
}

std::vector<int> LuenbergerEstimator::neighbour_ids() const {
  std::vector<int> ids;
  for (const auto& [j, nb] : neighbours()) ids.push_back(j);
  return ids;
}

const Eigen::MatrixXd& LuenbergerEstimator::L(int j) const {
  auto it = L_.find(j);
  if (it == L_.end()) throw Error("LuenbergerEstimator::L: " + std::to_string(j) + " is not an in-neighbour");
  return it->second;
}

LuenbergerEstimator::Key LuenbergerEstimator::active_key() const {
  Key key;
  key.reserve(neighbours().size() + 1);
  key.push_back(has_measurement());
  for (const auto& [j, nb] : neighbours()) key.push_back(nb.value.has_value());
  return key;
}

const ZohDiscretisation& LuenbergerEstimator::discretisation(const Key& key) {
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  // Columns of N: [K (if measured)], then -a_ij L_ij for each active j.
  int cols = key[0] ? m_ : 0;
  for (std::size_t p = 1; p < key.size(); ++p) cols += key[p] ? n_ : 0;
  Eigen::MatrixXd M = A_;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n_, cols);
  int col = 0;
  if (key[0]) {
    M -= K_ * C_;
    N.leftCols(m_) = K_;
    col = m_;
  }
  std::size_t p = 1;
  for (const auto& [j, nb] : neighbours()) {
    if (key[p++]) {
      const Eigen::MatrixXd& L = L_.at(j);
      M += nb.a * L;
      N.middleCols(col, n_) = -nb.a * L;
      col += n_;
    }
  }
  return cache_.emplace(key, zoh_discretise(M, N, h())).first->second;
}

void LuenbergerEstimator::step() {
  const Key key = active_key();
  const ZohDiscretisation& zd = discretisation(key);
  Eigen::VectorXd u(zd.Gamma.cols());
  Eigen::Index col = 0;
  if (has_measurement()) {
    u.head(m_) = measurement();
    col = m_;
  }
  for (const auto& [j, nb] : neighbours())
    if (nb.value) {
      u.segment(col, n_) = *nb.value;
      col += n_;
    }
  z_ = zd.Phi * z_ + zd.Gamma * u;
}

Eigen::VectorXd LuenbergerEstimator::derivative() const {
  Eigen::VectorXd dz = A_ * z_;
  if (has_measurement()) dz += K_ * (measurement() - C_ * z_);
  for (const auto& [j, nb] : neighbours())
    if (nb.value) dz += nb.a * L_.at(j) * (z_ - *nb.value);
  return dz;
}

}  // namespace resbed
