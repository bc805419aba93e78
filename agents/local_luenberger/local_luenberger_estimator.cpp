/// @file local_luenberger_estimator.cpp
#include "agents/local_luenberger/local_luenberger_estimator.hpp"

#include <cmath>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/matrix_shape.hpp"

namespace resbed {

int LocalLuenbergerEstimator::block_size(const LinearExosystemSpec& plant) {
  const int nx = plant.state_size(), n_agents = static_cast<int>(plant.sensors.size());
  if (n_agents < 1 || nx % n_agents != 0)
    throw Error("local_luenberger: n_x = " + std::to_string(nx) + " is not a multiple of N = " +
                std::to_string(n_agents) + " agents (each agent owns n_x / N states)");
  return nx / n_agents;
}

LocalLuenbergerEstimator::LocalLuenbergerEstimator(const LinearExosystemSpec& plant, const LocalLuenbergerSpec& spec,
                                                   const AgentSetup& setup)
    : SampledAgent(setup, block_size(plant), "LocalLuenbergerEstimator(agent " + std::to_string(setup.id) + ")") {
  const std::string who = "LocalLuenbergerEstimator(agent " + std::to_string(setup.id) + "): ";
  if (!std::isfinite(setup.step)) throw Error(who + "step h must be > 0");
  const int nx = plant.state_size(), n_agents = static_cast<int>(plant.sensors.size());
  if (plant.A.cols() != nx) throw Error(who + "A must be square, got " + dims(plant.A));
  if (plant.disturbance_size() > 0 || plant.B.cols() > 0)
    throw Error(who + "the local scheme has no disturbance model; the plant has n_d = " +
                std::to_string(plant.disturbance_size()));
  n_ = block_size(plant);
  const int id = setup.id;
  if (id < 1 || id > n_agents) throw Error(who + "agent id outside 1.." + std::to_string(n_agents));
  auto offset = [&](int j) { return static_cast<Eigen::Index>((j - 1) * n_); };

  const SensorSpec* sensor = nullptr;
  for (const SensorSpec& s : plant.sensors)
    if (s.agent == id) sensor = &s;
  if (sensor == nullptr || sensor->channels.empty()) throw Error(who + "the agent has no sensor");
  for (const ChannelSpec& c : sensor->channels) m_ += static_cast<int>(c.C.rows());
  if (measurement_size() != m_)
    throw Error(who + "the sensor has " + std::to_string(m_) + " rows, the agent's channels " +
                std::to_string(measurement_size()));
  C_ = Eigen::MatrixXd::Zero(m_, n_);
  Eigen::Index row = 0;
  for (const ChannelSpec& c : sensor->channels) {
    if (c.C.cols() != nx) throw Error(who + "channel C " + dims(c.C) + " needs " + std::to_string(nx) + " columns");
    Eigen::MatrixXd outside = c.C;
    outside.middleCols(offset(id), n_).setZero();
    if (!outside.isZero(0.0))
      throw Error(who + "its sensor reads states outside its own block " + std::to_string(offset(id) + 1) + ".." +
                  std::to_string(offset(id) + n_));
    if (c.D.size() > 0 && !c.D.isZero(0.0)) throw Error(who + "its sensor has a disturbance term D");
    C_.middleRows(row, c.C.rows()) = c.C.middleCols(offset(id), n_);
    row += c.C.rows();
  }

  A_ii_ = plant.A.block(offset(id), offset(id), n_, n_);
  for (int j = 1; j <= n_agents; ++j) {
    if (j == id) continue;
    const Eigen::MatrixXd A_ij = plant.A.block(offset(id), offset(j), n_, n_);
    if (neighbours().count(j))
      A_ij_[j] = A_ij;
    else if (!A_ij.isZero(0.0))
      throw Error(who + "A couples its block to agent " + std::to_string(j) + "'s (A_" + std::to_string(id) + "," +
                  std::to_string(j) + " != 0), which is not an in-neighbour");
  }

  L_ = spec.L;
  if (L_.rows() != n_ || L_.cols() != m_)
    throw Error(who + "L is " + dims(L_) + ", expected " + std::to_string(n_) + "x" + std::to_string(m_));
  if (spec.z0.size() == 0) {
    z_ = Eigen::VectorXd::Zero(n_);
  } else if (spec.z0.size() == n_) {
    z_ = spec.z0;
  } else {
    throw Error(who + "z0 has " + std::to_string(spec.z0.size()) + " entries, expected " + std::to_string(n_));
  }
  if (!A_ii_.allFinite() || !C_.allFinite() || !L_.allFinite() || !z_.allFinite())
    throw Error(who + "non-finite matrix entries");
}

const Eigen::MatrixXd& LocalLuenbergerEstimator::A_coupling(int j) const {
  auto it = A_ij_.find(j);
  if (it == A_ij_.end()) throw Error("LocalLuenbergerEstimator::A_coupling: " + std::to_string(j) + " is not an in-neighbour");
  return it->second;
}

LocalLuenbergerEstimator::Key LocalLuenbergerEstimator::active_key() const {
  Key key;
  key.reserve(neighbours().size() + 1);
  key.push_back(has_measurement());
  for (const auto& [j, nb] : neighbours()) key.push_back(nb.value.has_value());
  return key;
}

const ZohDiscretisation& LocalLuenbergerEstimator::discretisation(const Key& key) {
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  int cols = key[0] ? m_ : 0;
  for (std::size_t p = 1; p < key.size(); ++p) cols += key[p] ? n_ : 0;
  Eigen::MatrixXd M = A_ii_;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n_, cols);
  int col = 0;
  if (key[0]) {
    M -= L_ * C_;
    N.leftCols(m_) = L_;
    col = m_;
  }
  std::size_t p = 1;
  for (const auto& [j, nb] : neighbours())
    if (key[p++]) {
      N.middleCols(col, n_) = A_ij_.at(j);
      col += n_;
    }
  return cache_.emplace(key, zoh_discretise(M, N, h())).first->second;
}

void LocalLuenbergerEstimator::step() {
  const ZohDiscretisation& zd = discretisation(active_key());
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

Eigen::VectorXd LocalLuenbergerEstimator::derivative() const {
  Eigen::VectorXd dz = A_ii_ * z_;
  if (has_measurement()) dz += L_ * (measurement() - C_ * z_);
  for (const auto& [j, nb] : neighbours())
    if (nb.value) dz += A_ij_.at(j) * *nb.value;
  return dz;
}

}  // namespace resbed
