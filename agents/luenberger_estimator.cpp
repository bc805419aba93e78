/// @file luenberger_estimator.cpp
#include "agents/luenberger_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "resbed/errors.hpp"

namespace resbed {

namespace {

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

}  // namespace

LuenbergerEstimator::LuenbergerEstimator(const LinearExosystemSpec& plant, int agent,
                                         const LuenbergerSpec& spec,
                                         const std::map<int, double>& in_weights, double h)
    : agent_(agent), h_(h) {
  const std::string who = "LuenbergerEstimator(agent " + std::to_string(agent) + "): ";
  if (!(h > 0.0) || !std::isfinite(h)) throw Error(who + "step h must be > 0");
  const Eigen::Index nx = plant.A.rows();
  if (nx < 1 || plant.A.cols() != nx) throw Error(who + "A must be square, got " + dims(plant.A));
  const Eigen::Index nd = spec.augmented ? std::max(plant.S.rows(), plant.B.cols()) : 0;

  const SensorSpec* sensor = nullptr;
  for (const SensorSpec& s : plant.sensors)
    if (s.agent == agent) sensor = &s;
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
  for (const auto& [j, a] : in_weights) {
    if (!(a > 0.0)) continue;
    if (j == agent) throw Error(who + "an agent cannot be its own neighbour");
    auto over = spec.L_per_neighbour.find(j);
    const Eigen::MatrixXd& L = over != spec.L_per_neighbour.end() ? over->second : spec.L;
    if (L.rows() != n_ || L.cols() != n_)
      throw Error(who + "L for neighbour " + std::to_string(j) + " is " + dims(L) + ", expected " +
                  std::to_string(n_) + "x" + std::to_string(n_));
    nbrs_[j] = Neighbour{a, L, std::nullopt};
  }
  for (const auto& [j, L] : spec.L_per_neighbour)
    if (nbrs_.count(j) == 0) throw Error(who + "L_per_neighbour names " + std::to_string(j) + ", not a neighbour");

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

void LuenbergerEstimator::set_measurement(const Eigen::VectorXd& y) {
  if (y.size() != m_)
    throw Error("LuenbergerEstimator::set_measurement: size " + std::to_string(y.size()) + ", expected " +
                std::to_string(m_));
  y_ = y;
}

void LuenbergerEstimator::set_neighbour(int j, const Eigen::VectorXd& zj) {
  auto it = nbrs_.find(j);
  if (it == nbrs_.end())
    throw Error("LuenbergerEstimator::set_neighbour: " + std::to_string(j) + " is not an in-neighbour of " +
                std::to_string(agent_));
  if (zj.size() != n_)
    throw Error("LuenbergerEstimator::set_neighbour: size " + std::to_string(zj.size()) + ", expected " +
                std::to_string(n_));
  it->second.value = zj;
}

std::vector<int> LuenbergerEstimator::neighbours() const {
  std::vector<int> ids;
  for (const auto& [j, nb] : nbrs_) ids.push_back(j);
  return ids;
}

const Eigen::MatrixXd& LuenbergerEstimator::L(int j) const {
  auto it = nbrs_.find(j);
  if (it == nbrs_.end()) throw Error("LuenbergerEstimator::L: " + std::to_string(j) + " is not an in-neighbour");
  return it->second.L;
}

LuenbergerEstimator::Key LuenbergerEstimator::active_key() const {
  Key key;
  key.reserve(nbrs_.size() + 1);
  key.push_back(y_.has_value());
  for (const auto& [j, nb] : nbrs_) key.push_back(nb.value.has_value());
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
  for (const auto& [j, nb] : nbrs_) {
    if (key[p++]) {
      M += nb.a * nb.L;
      N.middleCols(col, n_) = -nb.a * nb.L;
      col += n_;
    }
  }
  return cache_.emplace(key, zoh_discretise(M, N, h_)).first->second;
}

void LuenbergerEstimator::step() {
  const Key key = active_key();
  const ZohDiscretisation& zd = discretisation(key);
  Eigen::VectorXd u(zd.Gamma.cols());
  Eigen::Index col = 0;
  if (y_) {
    u.head(m_) = *y_;
    col = m_;
  }
  for (const auto& [j, nb] : nbrs_)
    if (nb.value) {
      u.segment(col, n_) = *nb.value;
      col += n_;
    }
  z_ = zd.Phi * z_ + zd.Gamma * u;
}

Eigen::VectorXd LuenbergerEstimator::derivative() const {
  Eigen::VectorXd dz = A_ * z_;
  if (y_) dz += K_ * (*y_ - C_ * z_);
  for (const auto& [j, nb] : nbrs_)
    if (nb.value) dz += nb.a * nb.L * (z_ - *nb.value);
  return dz;
}

}  // namespace resbed
