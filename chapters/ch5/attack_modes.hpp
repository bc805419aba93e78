/// @file attack_modes.hpp
/// The attack modes of thesis section 5.3: for l sensors of which s are
/// attacked, S = {S subset {1..l} : |S| = s} = {S_1, ..., S_C}, C = C(l, s),
/// the switching matrix Q_eta = diag{rho_1(eta), ..., rho_l(eta)} with
/// rho_i = 0 for i in S_eta and 1 otherwise, the switching index
///   eta(t) = mod(q - 1, C) + 1   on [t_{q-1}, t_q)                     (5.5)
/// and the switched measurement
///   y_eta = 1 / (l - s) * sum_i (Q_eta y)_i                             (5.6)
/// (the mean of the sensors the mode keeps).
///
/// The order of S_1..S_C is not printed. ModeOrder::kLexicographic (the
/// default) lists the s-subsets in lexicographic order of their sorted
/// elements, i.e. MATLAB's nchoosek(1:l, s): for l = 4, s = 2,
///   {1,2}, {1,3}, {1,4}, {2,3}, {2,4}, {3,4},
/// so a = [0 5 0 5] is removed by eta = 5, after four switchings (the thesis'
/// Figure 5.3 shows three; docs/thesis-notes.md row 103).
/// kColexicographic orders by the largest element first ({1,2}, {1,3}, {2,3},
/// {1,4}, ...); an explicit list gives any other order.
/// s = 0 is allowed: one mode that keeps every sensor (y_eta is the mean of
/// all l sensors; the "no switching" ablation).
/// Sensor ids are 1-based throughout, as in the thesis.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/spec/choices.hpp"

namespace resbed::ch5 {

enum class ModeOrder { kLexicographic, kColexicographic };
inline const spec::Choices<ModeOrder> kModeOrders{
    "mode order", {{"lexicographic", ModeOrder::kLexicographic}, {"colexicographic", ModeOrder::kColexicographic}}};

class AttackModes {
 public:
  /// @pre l >= 1, 0 <= s <= l - 1 (Assumption 5.2.1), else resbed::Error.
  AttackModes(int l, int s, ModeOrder order = ModeOrder::kLexicographic);
  /// An explicit order: every s-subset of {1..l} exactly once (1-based,
  /// any element order within a set). Violations throw resbed::Error.
  AttackModes(int l, int s, std::vector<std::vector<int>> modes);

  int sensors() const { return l_; }
  int attacked() const { return s_; }
  /// C(l, s).
  int count() const { return static_cast<int>(modes_.size()); }
  /// S_eta, sorted ascending, 1-based sensor ids. @pre 1 <= eta <= count().
  const std::vector<int>& excluded(int eta) const;
  /// {1..l} \ S_eta, ascending.
  std::vector<int> kept(int eta) const;
  /// The diagonal of Q_eta (l entries of 0 or 1).
  Eigen::VectorXd selection(int eta) const;
  /// (5.5): the index on [t_{q-1}, t_q), q >= 1.
  int index_for(int q) const;
  /// (5.6) for the l measurements y. @pre y.size() == l.
  double switched_measurement(const Eigen::VectorXd& y, int eta) const;
  /// The 1-based index of the mode whose excluded set equals `set` (any
  /// order), or 0 if none.
  int find(std::vector<int> set) const;
  /// "{2,4}".
  static std::string format(const std::vector<int>& set);

 private:
  void check_eta(int eta) const;
  int l_ = 0, s_ = 0;
  std::vector<std::vector<int>> modes_;
};

/// C(l, s) for 0 <= s <= l.
long long binomial(int l, int s);

}  // namespace resbed::ch5
