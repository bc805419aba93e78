/// @file ch3_multi_disturbance_model.hpp
/// The plant of thesis chapter 3, (3.1)-(3.5), with section 3.6's
/// nonlinearities (docs/thesis-notes.md rows 22-29):
///   x'  = A x + G g(x,t) + Bw w,        g(x,t) = g_gain sin(omega t) x,
///   d_i' = S_i d_i                      (one harmonic exosystem per sensor),
///   y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i,   h(x,t) = h_gain sin(omega t) x.
/// The FDI term D2_i f_i of (3.2) is not added here: the attacker middlebox
/// injects it on the measurement link.
/// State z = [x; d_1; ...; d_N] (names x1.., d1..), w (size n_w) is the held
/// process noise of PlantModel (drawn by the plant node, ||w|| <= beta_1).
/// v_i(t_k) is a pure function of (seed, sensor, k): entry r is
///   v_bound (2 u - 1),  u = Rng(derive_seed(seed, "v<i>@<k>")).uniform01() (r-th draw),
/// k = round(t / step), i.e. uniform in [-beta_2, beta_2]^n_v, independent per
/// sample and sensor, and the same whenever the sample is measured.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>

#include "chapters/ch3/ch3_plant_spec.hpp"
#include "resbed/plant_model.hpp"

namespace resbed {

class Ch3MultiDisturbanceModel final : public PlantModel {
 public:
  /// @param spec  a validated ch3_multi_disturbance plant
  /// @param step  sample period h [s] (> 0), to index the measurement noise
  /// @param noise_seed  seed of the measurement noise (derive_seed(root, "plant.measurement_noise"))
  /// Shape violations throw resbed::Error.
  Ch3MultiDisturbanceModel(const Ch3PlantSpec& spec, double step, uint64_t noise_seed);

  int state_size() const override { return nx_ + nd_; }
  int input_size() const override { return 0; }
  int noise_size() const override { return static_cast<int>(Bw_.cols()); }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override;
  void derivatives(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& zdot) const override;
  std::vector<int> sensor_ids() const override;
  std::vector<int> channel_sizes(int sensor) const override;
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& z, int sensor, int channel) const override;

  /// v_i at sample k (size n_v), as used by measure().
  Eigen::VectorXd measurement_noise(int sensor, int64_t k) const;

 private:
  struct Sensor {
    Eigen::MatrixXd C, D, H, Dv;  // D: m x n_d (D1_i in d_i's columns)
  };
  const Sensor& sensor(int id) const;
  int nx_ = 0, nd_ = 0;
  Eigen::MatrixXd A_, S_, Bw_, G_;
  Eigen::VectorXd z0_;
  double g_gain_ = 0, h_gain_ = 0, omega_ = 0, v_bound_ = 0, step_ = 0;
  uint64_t seed_ = 0;
  std::map<int, Sensor> sensors_;
};

}  // namespace resbed
