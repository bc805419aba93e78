/// @file luenberger_estimator.hpp
/// The distributed Luenberger-type estimator (1.3) of one agent i:
///
///   zhat_i' = A_e zhat_i + K_i (y_i - C_e,i zhat_i)
///             + sum_{j in N_i} a_ij L_ij (zhat_i - zhat_j),
///
/// on the estimator model (A_e, C_e,i):
///   augmented:      A_e = [[A, B], [0, S]],  C_e,i = [C_i  D_i],  zhat = [xhat; dhat],
///   not augmented:  A_e = A,                 C_e,i = C_i,         zhat = xhat,
/// with C_i, D_i the matrices of all channels of agent i's sensor stacked in
/// channel order (y_i is the stacked measurement). Signs are those of (1.3):
/// consensus needs L_ij "negative", e.g. L_ij = -c I.
///
/// Sampled data. Over [t_k, t_k + h) the latest delivered measurement y_i and
/// the latest delivered neighbour estimates zhat_j are held constant (ZOH,
/// the hold of (4.13) under DoS), so one step is the exact solution
///   zhat_{k+1} = Phi zhat_k + Gamma [y_i; zhat_j1; ...; zhat_jp],
///   [Phi, Gamma] = ZOH of  M = A_e - K_i C_e,i + sum_{j active} a_ij L_ij,
///                          N = [K_i, -a_j1 L_ij1, ..., -a_jp L_ijp]
/// (zoh.hpp). Terms whose value has never been delivered are absent: no local
/// innovation before the first measurement; neighbour j is "active" once its
/// first estimate arrived. (Phi, Gamma) are cached per active set.
/// Pure: no DDS, no clock, no I/O. Its spec is LuenbergerSpec (agent kind
/// `luenberger`, luenberger_kind.cpp).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <vector>

#include "agents/luenberger/luenberger_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/sampled_agent.hpp"
#include "resbed/zoh.hpp"

namespace resbed {

/// As an agent algorithm it transmits its estimate zhat_i to every
/// out-neighbour in every step (continuous communication, as (1.3) assumes).
class LuenbergerEstimator final : public SampledAgent {
 public:
  /// @param plant  the plant model the estimator is designed on
  /// @param spec   gains: K (n x m_i), L (n x n, default L_ij for every
  ///               neighbour), L_per_neighbour overrides, z0 (size n, or
  ///               empty for zeros); n = n_x + n_d if augmented, else n_x
  /// @param setup  agent id i (must own a sensor in plant.sensors), the
  ///               in-neighbours j -> a_ij (entries <= 0 are dropped), its
  ///               sensor's channel sizes, the step h > 0
  /// Violations of the shapes throw resbed::Error.
  LuenbergerEstimator(const LinearExosystemSpec& plant, const LuenbergerSpec& spec, const AgentSetup& setup);

  /// Advances the estimate by one period h with the held values.
  void step();
  void advance(uint32_t) override { step(); }
  /// Every step: the estimate at t_{k+1}.
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return z_; }

  /// zhat_i at the current step.
  const Eigen::VectorXd& record() const override { return z_; }
  const Eigen::VectorXd& estimate() const { return z_; }
  /// Right-hand side of (1.3) at the current estimate and held values
  /// (absent terms omitted as in step()).
  Eigen::VectorXd derivative() const;

  /// n = n_x + n_d if augmented, else n_x.
  static int model_size(const LinearExosystemSpec& plant, const LuenbergerSpec& spec);

  int agent() const { return id(); }
  int state_size() const { return n_; }
  double step_size() const { return h(); }
  /// In-neighbour ids, ascending.
  std::vector<int> neighbour_ids() const;
  /// Number of distinct active sets seen so far (size of the (Phi, Gamma) cache).
  std::size_t cached_discretisations() const { return cache_.size(); }

  const Eigen::MatrixXd& A() const { return A_; }  ///< A_e
  const Eigen::MatrixXd& C() const { return C_; }  ///< C_e,i
  const Eigen::MatrixXd& K() const { return K_; }
  /// L_ij. @pre j is an in-neighbour.
  const Eigen::MatrixXd& L(int j) const;

 private:
  /// Bit 0: measurement delivered; bit p+1: p-th neighbour (ascending id) active.
  using Key = std::vector<bool>;
  Key active_key() const;
  const ZohDiscretisation& discretisation(const Key& key);

  int n_ = 0, m_ = 0;
  Eigen::MatrixXd A_, C_, K_;
  std::map<int, Eigen::MatrixXd> L_;  ///< per in-neighbour
  Eigen::VectorXd z_;
  std::map<Key, ZohDiscretisation> cache_;
};

}  // namespace resbed
