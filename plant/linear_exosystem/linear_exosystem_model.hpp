/// @file linear_exosystem_model.hpp
/// Linear plant driven by an exosystem disturbance (thesis (1.1), (4.1)):
///   x' = A x + B d + F u,
///   d' = S d + gamma,                 (w = gamma, the bounded process noise)
///   y_{i,c} = C_{i,c} x + D_{i,c} d.
/// State z = [x; d] (n_x + n_d), names x1..x{n_x}, d1..d{n_d}.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "resbed/plant_model.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"

namespace resbed {

class LinearExosystemModel final : public PlantModel {
 public:
  /// Copies and checks the spec. Empty (0x0) B, S, F, D, d0 are read as
  /// "no such part" (n_d = 0 or n_u = 0).
  /// @pre A n_x x n_x (n_x >= 1); B n_x x n_d; S n_d x n_d; F n_x x n_u;
  ///      x0 size n_x; d0 size n_d; every channel C m x n_x, D m x n_d;
  ///      sensor agent ids distinct and >= 1. Violations throw resbed::Error.
  explicit LinearExosystemModel(const LinearExosystemSpec& spec);

  int state_size() const override { return nx_ + nd_; }
  int input_size() const override { return nu_; }
  int noise_size() const override { return nd_; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override;
  void derivatives(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& u,
                   const Eigen::VectorXd& w, Eigen::VectorXd& zdot) const override;
  std::vector<int> sensor_ids() const override;
  std::vector<int> channel_sizes(int sensor) const override;
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& z, int sensor, int channel) const override;

  int x_size() const { return nx_; }
  int d_size() const { return nd_; }
  /// A_z = [[A, B], [0, S]]: z' = A_z z + [F; 0] u + [0; I] w.
  Eigen::MatrixXd augmented_A() const;
  /// [F; 0] ((n_x + n_d) x n_u).
  Eigen::MatrixXd augmented_input() const;
  /// [0; I] ((n_x + n_d) x n_d).
  Eigen::MatrixXd augmented_noise() const;
  /// [C_{i,c}  D_{i,c}] (m x (n_x + n_d)).
  Eigen::MatrixXd augmented_output(int sensor, int channel) const;

 private:
  struct Channel {
    Eigen::MatrixXd C, D;
  };
  const std::vector<Channel>& channels_of(int sensor) const;
  const Channel& channel_of(int sensor, int channel) const;

  int nx_ = 0, nd_ = 0, nu_ = 0;
  Eigen::MatrixXd A_, B_, S_, F_;
  Eigen::VectorXd x0_, d0_;
  std::map<int, std::vector<Channel>> sensors_;
};

}  // namespace resbed
