/// @file linear_exosystem_model.cpp
#include "plant/linear_exosystem/linear_exosystem_model.hpp"

#include <algorithm>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/matrix_shape.hpp"

namespace resbed {

namespace {

// An empty matrix stands for a part of size zero: give it its proper shape.
Eigen::MatrixXd shaped(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.size() == 0) return Eigen::MatrixXd::Zero(rows, cols);
  return m;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("LinearExosystemModel: " + what);
}

}  // namespace

LinearExosystemModel::LinearExosystemModel(const LinearExosystemSpec& spec) {
  nx_ = static_cast<int>(spec.A.rows());
  require(nx_ >= 1 && spec.A.cols() == nx_, "A must be square and non-empty, got " + dims(spec.A));
  nd_ = static_cast<int>(std::max(spec.S.rows(), spec.B.cols()));
  nu_ = static_cast<int>(spec.F.cols());
  A_ = spec.A;
  B_ = shaped(spec.B, nx_, nd_);
  S_ = shaped(spec.S, nd_, nd_);
  F_ = shaped(spec.F, nx_, nu_);
  require(B_.rows() == nx_ && B_.cols() == nd_, "B must be " + std::to_string(nx_) + "x" +
                                                    std::to_string(nd_) + ", got " + dims(B_));
  require(S_.rows() == nd_ && S_.cols() == nd_,
          "S must be " + std::to_string(nd_) + "x" + std::to_string(nd_) + ", got " + dims(S_));
  require(F_.rows() == nx_, "F must have " + std::to_string(nx_) + " rows, got " + dims(F_));
  x0_ = spec.x0.size() == 0 ? Eigen::VectorXd::Zero(nx_) : spec.x0;
  d0_ = spec.d0.size() == 0 ? Eigen::VectorXd::Zero(nd_) : spec.d0;
  require(x0_.size() == nx_, "x0 must have " + std::to_string(nx_) + " entries");
  require(d0_.size() == nd_, "d0 must have " + std::to_string(nd_) + " entries");
  require(A_.allFinite() && B_.allFinite() && S_.allFinite() && F_.allFinite() &&
              x0_.allFinite() && d0_.allFinite(),
          "non-finite matrix entries");

  for (const SensorSpec& s : spec.sensors) {
    require(s.agent >= 1, "sensor agent id must be >= 1, got " + std::to_string(s.agent));
    require(sensors_.count(s.agent) == 0, "duplicate sensor of agent " + std::to_string(s.agent));
    require(!s.channels.empty(), "sensor of agent " + std::to_string(s.agent) + " has no channel");
    std::vector<Channel>& chans = sensors_[s.agent];
    for (const ChannelSpec& c : s.channels) {
      const Eigen::Index m = c.C.size() != 0 ? c.C.rows() : c.D.rows();
      Channel ch{shaped(c.C, m, nx_), shaped(c.D, m, nd_)};
      require(m >= 1 && ch.C.rows() == m && ch.C.cols() == nx_ && ch.D.rows() == m && ch.D.cols() == nd_,
              "channel of agent " + std::to_string(s.agent) + ": C " + dims(ch.C) + ", D " +
                  dims(ch.D) + " do not fit n_x = " + std::to_string(nx_) +
                  ", n_d = " + std::to_string(nd_));
      require(ch.C.allFinite() && ch.D.allFinite(), "non-finite channel matrix");
      chans.push_back(std::move(ch));
    }
  }
}

std::vector<std::string> LinearExosystemModel::state_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= nx_; ++i) names.push_back("x" + std::to_string(i));
  for (int i = 1; i <= nd_; ++i) names.push_back("d" + std::to_string(i));
  return names;
}

Eigen::VectorXd LinearExosystemModel::initial_state() const {
  Eigen::VectorXd z(nx_ + nd_);
  z << x0_, d0_;
  return z;
}

void LinearExosystemModel::derivatives(double /*t*/, const Eigen::VectorXd& z, const Eigen::VectorXd& u,
                                       const Eigen::VectorXd& w, Eigen::VectorXd& zdot) const {
  if (z.size() != nx_ + nd_ || u.size() != nu_ || w.size() != nd_)
    throw Error("LinearExosystemModel::derivatives: sizes z " + std::to_string(z.size()) + ", u " +
                std::to_string(u.size()) + ", w " + std::to_string(w.size()) + " expected " +
                std::to_string(nx_ + nd_) + ", " + std::to_string(nu_) + ", " + std::to_string(nd_));
  zdot.resize(nx_ + nd_);
  const auto x = z.head(nx_);
  const auto d = z.tail(nd_);
  zdot.head(nx_) = A_ * x + B_ * d + F_ * u;
  zdot.tail(nd_) = S_ * d + w;
}

std::vector<int> LinearExosystemModel::sensor_ids() const {
  std::vector<int> ids;
  for (const auto& [id, chans] : sensors_) ids.push_back(id);
  return ids;
}

const std::vector<LinearExosystemModel::Channel>& LinearExosystemModel::channels_of(int sensor) const {
  auto it = sensors_.find(sensor);
  if (it == sensors_.end()) throw Error("LinearExosystemModel: no sensor of agent " + std::to_string(sensor));
  return it->second;
}

const LinearExosystemModel::Channel& LinearExosystemModel::channel_of(int sensor, int channel) const {
  const auto& chans = channels_of(sensor);
  if (channel < 0 || channel >= static_cast<int>(chans.size()))
    throw Error("LinearExosystemModel: sensor of agent " + std::to_string(sensor) + " has no channel " +
                std::to_string(channel));
  return chans[channel];
}

std::vector<int> LinearExosystemModel::channel_sizes(int sensor) const {
  std::vector<int> sizes;
  for (const Channel& c : channels_of(sensor)) sizes.push_back(static_cast<int>(c.C.rows()));
  return sizes;
}

Eigen::VectorXd LinearExosystemModel::measure(double /*t*/, const Eigen::VectorXd& z, int sensor,
                                              int channel) const {
  if (z.size() != nx_ + nd_) throw Error("LinearExosystemModel::measure: wrong state size");
  const Channel& c = channel_of(sensor, channel);
  return c.C * z.head(nx_) + c.D * z.tail(nd_);
}

Eigen::MatrixXd LinearExosystemModel::augmented_A() const {
  Eigen::MatrixXd Az = Eigen::MatrixXd::Zero(nx_ + nd_, nx_ + nd_);
  Az.topLeftCorner(nx_, nx_) = A_;
  Az.topRightCorner(nx_, nd_) = B_;
  Az.bottomRightCorner(nd_, nd_) = S_;
  return Az;
}

Eigen::MatrixXd LinearExosystemModel::augmented_input() const {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nx_ + nd_, nu_);
  G.topRows(nx_) = F_;
  return G;
}

Eigen::MatrixXd LinearExosystemModel::augmented_noise() const {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nx_ + nd_, nd_);
  G.bottomRows(nd_) = Eigen::MatrixXd::Identity(nd_, nd_);
  return G;
}

Eigen::MatrixXd LinearExosystemModel::augmented_output(int sensor, int channel) const {
  const Channel& c = channel_of(sensor, channel);
  Eigen::MatrixXd Cz(c.C.rows(), nx_ + nd_);
  Cz << c.C, c.D;
  return Cz;
}

}  // namespace resbed
