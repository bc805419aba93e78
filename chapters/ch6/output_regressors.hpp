/// @file output_regressors.hpp
/// The known output nonlinearities f_{i,p}(y_i), p = 1..ν_i, of a follower in
/// output-feedback form (6.1):
///   ẋ_i = A_o x_i + Σ_p G_{i,p} f_{i,p}(y_i) + B_i u_i,  f_{i,p}(y) ∈ R^{q n_i},
/// split into n_i blocks f_{i,p,k}(y) ∈ R^q. The controller knows these
/// functions (not the matrices A_{i,p}). The K-filters (6.30) need every block
/// in double; the stabilising function α_{i,1} needs the first block
/// f_{i,p,1}(y) also in AutoDiff scalars, to differentiate α_{i,1} in y.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "chapters/ch6/autodiff.hpp"

namespace resbed::ch6 {

class OutputRegressors {
 public:
  virtual ~OutputRegressors() = default;
  virtual int q() const = 0;       ///< output dimension
  virtual int order() const = 0;   ///< n_i (blocks per f_{i,p})
  virtual int count() const = 0;   ///< ν_i
  /// f_{i,p}(y), p = 1..count() (index p−1), each q·n_i entries, in double
  /// and (for the reference's exact Jacobian) in JacScalar.
  virtual void values(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f) const = 0;
  virtual void values(const JacVector& y, std::vector<JacVector>& f) const = 0;
  /// f_{i,p,1}(y) (the first q entries of f_{i,p}) in double and in the
  /// AutoDiff scalars that differentiate α_{i,1} in y.
  virtual void first_blocks(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f1) const = 0;
  virtual void first_blocks(const AdVector& y, std::vector<AdVector>& f1) const = 0;
  virtual void first_blocks(const JacVector& y, std::vector<JacVector>& f1) const = 0;
  virtual void first_blocks(const NestedVector& y, std::vector<NestedVector>& f1) const = 0;
};

/// The double pendulum's regressors (6.77) (q = 2, n_i = 2, ν_i = 2):
///   f_{i,1}(y) = [0, 0, sin y_1, sin y_2],  f_{i,2}(y) = [0, 0, ρ̃_1(y), ρ̃_2(y)],
/// so f_{i,p,1} = 0.
class DoublePendulumRegressors final : public OutputRegressors {
 public:
  int q() const override { return 2; }
  int order() const override { return 2; }
  int count() const override { return 2; }
  void values(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f) const override { values_of(y, f); }
  void values(const JacVector& y, std::vector<JacVector>& f) const override { values_of(y, f); }
  void first_blocks(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f1) const override { zeros(y, f1); }
  void first_blocks(const AdVector& y, std::vector<AdVector>& f1) const override { zeros(y, f1); }
  void first_blocks(const JacVector& y, std::vector<JacVector>& f1) const override { zeros(y, f1); }
  void first_blocks(const NestedVector& y, std::vector<NestedVector>& f1) const override { zeros(y, f1); }

 private:
  template <typename S>
  static void values_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y, std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& f);
  /// f_{p,1} = 0, as constants of y's scalar type (derivatives sized like y's).
  template <typename S>
  static void zeros(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y, std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& f1);
};

}  // namespace resbed::ch6
