/// @file local_luenberger_estimator.hpp
/// A partitioned (local) distributed Luenberger estimator: agent i estimates
/// only its own block x_i of the plant state and takes the coupling terms
/// from the estimates its graph neighbours send,
///
///   xhat_i' = A_ii xhat_i + sum_{j in N_i} A_ij xhat_j + L_i (y_i - C_i xhat_i),
///
/// on a plant x' = A x whose state is split into N equal contiguous blocks,
/// block i = entries (i-1) n_b + 1 .. i n_b with n_b = n_x / N (agent i's own
/// generator). Requirements (checked): n_x is a multiple of N; no
/// disturbance model (n_d = 0); agent i's sensor reads only block i
/// (y_i = C_i x_i); A_ij = 0 unless j is an in-neighbour of i (the
/// coupling the scheme would otherwise ignore). The topology's weights a_ij
/// only say who receives from whom; the coupling is A_ij itself.
/// With every neighbour's estimate delivered the stacked error obeys
/// e' = (A - blockdiag(L_i C_i)) e, so the scheme converges iff that matrix
/// is Hurwitz (e.g. A symmetric negative definite and L_i C_i >= 0).
///
/// Per step the work is O(n_b^2 + |N_i| n_b^2): it grows with the
/// neighbourhood, not with N (the whole-state `luenberger` is O(n_x^2)).
///
/// Sampled data as in `luenberger` (luenberger_estimator.hpp): over
/// [t_k, t_k + h) the latest delivered y_i and neighbour estimates are held
/// (ZOH), so one step is exact:
///   xhat_{k+1} = Phi xhat_k + Gamma [y_i; xhat_j1; ...],
///   [Phi, Gamma] = ZOH of M = A_ii - L_i C_i,  N = [L_i, A_ij1, ..., A_ijp],
/// cached per active set. A term whose value was never delivered is absent
/// (no innovation before the first measurement; neighbour j counts once its
/// first estimate arrived). It transmits xhat_i to every out-neighbour in
/// every step. Pure: no DDS, no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <vector>

#include "agents/local_luenberger/local_luenberger_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/sampled_agent.hpp"
#include "resbed/zoh.hpp"

namespace resbed {

class LocalLuenbergerEstimator final : public SampledAgent {
 public:
  /// @param plant  x' = A x, one sensor per agent (N = plant.sensors.size())
  /// @param spec   L (n_b x m_i), z0 (n_b entries, or empty for zeros)
  /// @param setup  agent id i, in-neighbours, its channels, h > 0
  /// Violations of the requirements above throw resbed::Error.
  LocalLuenbergerEstimator(const LinearExosystemSpec& plant, const LocalLuenbergerSpec& spec, const AgentSetup& setup);

  /// n_b = n_x / N. @throws resbed::Error if N does not divide n_x.
  static int block_size(const LinearExosystemSpec& plant);

  void step();
  void advance(uint32_t) override { step(); }
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return z_; }
  /// xhat_i (n_b entries) at the current step.
  const Eigen::VectorXd& record() const override { return z_; }
  const Eigen::VectorXd& estimate() const { return z_; }
  /// Right-hand side at the current estimate and held values (absent terms omitted).
  Eigen::VectorXd derivative() const;

  int block() const { return n_; }
  const Eigen::MatrixXd& A_own() const { return A_ii_; }  ///< A_ii
  const Eigen::MatrixXd& C() const { return C_; }         ///< C_i on block i
  /// A_ij of in-neighbour j. @pre j is an in-neighbour.
  const Eigen::MatrixXd& A_coupling(int j) const;

 private:
  using Key = std::vector<bool>;  ///< bit 0: measured; bit p+1: p-th neighbour active
  Key active_key() const;
  const ZohDiscretisation& discretisation(const Key& key);

  int n_ = 0, m_ = 0;
  Eigen::MatrixXd A_ii_, C_, L_;
  std::map<int, Eigen::MatrixXd> A_ij_;  ///< per in-neighbour
  Eigen::VectorXd z_;
  std::map<Key, ZohDiscretisation> cache_;
};

}  // namespace resbed
