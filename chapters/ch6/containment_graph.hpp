/// @file containment_graph.hpp
/// The communication graph of thesis chapter 6 and the containment
/// reference (6.10):
///
///   adjacency A = [a_ij] ∈ R^{(N+M)×(N+M)}, a_ij > 0 iff agent i receives from j
///   Laplacian L = [l_ij], l_ii = Σ_{j≠i} a_ij, l_ij = −a_ij
///   (6.6)  L = [[L1, L2], [0, 0]],  L1 ∈ R^{N×N}, L2 ∈ R^{N×M}
///   (6.10) r = [r_1; …; r_N] = −(L1⁻¹ L2 ⊗ I_q) Y,  Y = [y_{N+1}; …; y_{N+M}]
///
/// Agents are numbered 1..N+M (1-based, as in the thesis): followers 1..N,
/// leaders N+1..N+M. Under Assumption 6.2.2 (every follower is reached by a
/// leader) L1 is a nonsingular M-matrix and W = −L1⁻¹ L2 is entrywise
/// nonnegative with unit row sums, so each r_i is a convex combination of
/// the leaders' outputs (it lies in Z(t) of (6.7)).
#pragma once

#include <Eigen/Dense>
#include <utility>
#include <vector>

namespace resbed::ch6 {

class ContainmentGraph {
 public:
  /// @param followers N >= 1, @param leaders M >= 1
  /// @param adjacency (N+M)×(N+M), a_ii = 0, a_ij >= 0, leader rows zero
  /// (leaders have no in-neighbours), and Assumption 6.2.2. Violations throw
  /// resbed::Error.
  ContainmentGraph(int followers, int leaders, Eigen::MatrixXd adjacency);

  /// The graph with a_ij = 1 for every (i, j) in edges (1-based) and 0 otherwise.
  static ContainmentGraph from_edges(int followers, int leaders, const std::vector<std::pair<int, int>>& edges);
  /// §6.5: a12 = a21 = a23 = a32 = a14 = a34 = a25 = a36 = 1 (N = M = 3).
  static ContainmentGraph thesis_section_6_5();

  int followers() const { return n_; }
  int leaders() const { return m_; }
  const Eigen::MatrixXd& adjacency() const { return a_; }
  /// a_ij with 1-based agent ids.
  double weight(int i, int j) const { return a_(i - 1, j - 1); }
  Eigen::MatrixXd laplacian() const;
  Eigen::MatrixXd l1() const;
  Eigen::MatrixXd l2() const;
  /// W = −L1⁻¹ L2 (N×M).
  Eigen::MatrixXd containment_weights() const;
  /// j with a_ij > 0, ascending (1-based).
  std::vector<int> in_neighbours(int i) const;
  /// i with a_ij > 0, ascending (1-based).
  std::vector<int> out_neighbours(int j) const;

 private:
  int n_, m_;
  Eigen::MatrixXd a_;
};

/// r = (W ⊗ I_q) Y of (6.10) with W = containment_weights(): r_i = Σ_j W_ij y_{N+j}.
/// @pre Y.size() == W.cols() * q, q >= 1.
Eigen::VectorXd containment_reference(const Eigen::MatrixXd& W, const Eigen::VectorXd& Y, int q);

}  // namespace resbed::ch6
