/// @file problem.hpp
/// LMI modelling layer: declare matrix unknowns, state linear matrix
/// inequalities and equalities on affine expressions of them, minimise a
/// linear objective, solve (csdp_solver.hpp) and verify the result
/// independently (verify()).
///
/// Unknowns. Every declared variable contributes scalar unknowns y_k:
///   symmetric n x n:  the upper triangle of each diagonal block (a block-
///                     diagonal structure diag(X_1, ..., X_N) leaves the
///                     off-diagonal blocks identically zero);
///   full r x c:       every entry of each diagonal block (for block sizes
///                     r_1..r_N, c_1..c_N, X = diag(X_1, ..., X_N) with X_i
///                     r_i x c_i, possibly non-square);
///   scalar:           one unknown.
/// With P = diag(P_i) and Q = diag(Q_i) of matching block sizes, the gain
/// K = P^-1 Q = diag(P_i^-1 Q_i) is per agent.
///
/// Expressions. An Expr is an affine matrix function of the unknowns,
///   E(y) = E_0 + sum_t L_t X_t R_t   (or L_t X_t^T R_t, or s_t M_t for a scalar s_t),
/// closed under +, -, scalar and matrix products, transposition, sym(E) =
/// E + E^T (the thesis' H{.}) and block assembly (Schur complements).
///
/// Constraints.
///   LMI "F < 0" with margin delta:  lambda_max(F(y)) <= -delta,
///   LMI "F > 0" with margin delta:  lambda_min(F(y)) >=  delta,
///   equality E(y) = 0 (every entry).
/// Equalities are not passed to the solver as two opposite inequalities:
/// with A_eq y = b_eq, y = y_0 + N z (N a basis of ker A_eq, y_0 the least-
/// squares particular solution) and the SDP is solved in z.
/// Objective: minimise c^T y (+ constant) given as a 1x1 Expr; without one the
/// problem is a pure feasibility problem.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace resbed::lmi {

/// Handle of a variable declared in a Problem.
struct Var {
  int id = -1;
};

/// Affine matrix expression of the unknowns (see file comment).
class Expr {
 public:
  /// One term: left * X * right (X^T if transposed); for a scalar variable
  /// s the term is s * left (right unused).
  struct Term {
    int var = -1;
    Eigen::MatrixXd left, right;
    bool transposed = false;
    bool scalar = false;
  };

  Expr() = default;
  /// The constant matrix M.
  explicit Expr(Eigen::MatrixXd constant);
  /// rows x cols zero.
  static Expr zero(Eigen::Index rows, Eigen::Index cols);
  static Expr identity(Eigen::Index n, double scale = 1.0);

  Eigen::Index rows() const { return constant_.rows(); }
  Eigen::Index cols() const { return constant_.cols(); }
  const Eigen::MatrixXd& constant() const { return constant_; }
  const std::vector<Term>& terms() const { return terms_; }

  Expr transpose() const;
  Expr& operator+=(const Expr& o);
  Expr& operator-=(const Expr& o);

  friend Expr operator+(Expr a, const Expr& b) { return a += b; }
  friend Expr operator-(Expr a, const Expr& b) { return a -= b; }
  friend Expr operator-(const Expr& a) { return -1.0 * a; }
  friend Expr operator*(double s, const Expr& e);
  friend Expr operator*(const Eigen::MatrixXd& m, const Expr& e);
  friend Expr operator*(const Expr& e, const Eigen::MatrixXd& m);

 private:
  friend class Problem;
  Eigen::MatrixXd constant_;
  std::vector<Term> terms_;
};

/// E + E^T (the thesis' H{E}). @pre E square.
Expr sym(const Expr& e);

/// Block matrix from a grid of blocks. A missing block (nullopt) below the
/// diagonal is the transpose of its mirror block, so a symmetric block
/// matrix (e.g. a Schur complement [[F, G], [G^T, H]]) is given by its upper
/// triangle. Missing blocks above the diagonal are errors; write Expr::zero.
/// Block sizes must agree along rows and columns (throws resbed::Error).
Expr blocks(const std::vector<std::vector<std::optional<Expr>>>& grid);

/// Direction of an LMI.
enum class Sense { kNegative, kPositive };  ///< F <= -margin I, F >= margin I

/// A solver outcome.
enum class SolveStatus {
  kSolved,      ///< optimal to the solver's tolerances
  kInaccurate,  ///< a solution near optimal / near feasible: verify before use
  kInfeasible,  ///< the LMIs (with their margins and equalities) have no solution
  kUnbounded,   ///< the objective is unbounded below
  kFailed,      ///< numerical failure (iteration limit, stuck, singular, NaN)
};
const char* to_string(SolveStatus s);

/// An LMI or equality after compilation into the reduced unknowns z:
/// G(z) = G_0 + sum_j z_j G_j >= margin I (LMIs are normalised to ">= margin";
/// F <= -margin becomes -F >= margin). coef column j holds vec(G_j).
struct CompiledBlock {
  std::string name;
  int size = 0;
  double margin = 0.0;
  Eigen::MatrixXd g0;
  Eigen::MatrixXd coef;  ///< (size*size) x n_z
};

/// The SDP in the reduced unknowns z, ready for a backend:
///   minimise c^T z + c0  s.t.  G_b(z) >= margin_b I for every block b,
/// with y = y0 + N z.
struct CompiledProblem {
  std::vector<CompiledBlock> blocks;
  Eigen::VectorXd c;
  double c0 = 0.0;
  Eigen::VectorXd y0;
  Eigen::MatrixXd N;
  int unknowns() const { return static_cast<int>(N.rows()); }  ///< size of y
  int reduced() const { return static_cast<int>(N.cols()); }   ///< size of z
};

/// Values of all unknowns y plus the solver's report.
struct Solution {
  SolveStatus status = SolveStatus::kFailed;
  int solver_code = -1;         ///< the backend's own return code
  std::string solver_message;   ///< the backend's meaning of solver_code
  double objective = 0.0;       ///< c^T y + c0 at y
  double seconds = 0.0;         ///< wall time of the backend call
  Eigen::VectorXd y;
};

/// One checked constraint. slack = lambda_min(G) - margin for LMIs (>= 0
/// means satisfied with its margin); for equalities -max|E(y)|.
struct ConstraintCheck {
  std::string name;
  bool equality = false;
  double slack = 0.0;
  double required = 0.0;  ///< the check passes if slack >= required
  bool passed = false;
};

struct Verification {
  bool passed = false;
  std::vector<ConstraintCheck> checks;
  std::string summary() const;  ///< one line per failed check, or "all N constraints hold"
  /// min over the checks of slack - required (+inf without checks).
  double min_slack_over_required() const;
};

/// An LMI problem (see file comment).
class Problem {
 public:
  /// Symmetric n x n unknown.
  Var symmetric(const std::string& name, int n);
  /// Block-diagonal symmetric unknown diag(X_1, ..., X_N), X_i of size block_sizes[i].
  Var symmetric(const std::string& name, const std::vector<int>& block_sizes);
  /// Full rows x cols unknown.
  Var full(const std::string& name, int rows, int cols);
  /// Block-diagonal full unknown diag(X_1, ..., X_N), X_i row_blocks[i] x col_blocks[i].
  Var full(const std::string& name, const std::vector<int>& row_blocks, const std::vector<int>& col_blocks);
  /// Scalar unknown.
  Var scalar(const std::string& name);

  /// The variable as an expression (X itself; a scalar as 1x1).
  Expr x(Var v) const;
  /// s * M for a scalar variable s.
  Expr scaled(Var s, const Eigen::MatrixXd& m) const;

  /// F <= -margin I (kNegative) or F >= margin I (kPositive). F must be
  /// square and symmetric in every coefficient (checked at compile()).
  void add_lmi(const std::string& name, const Expr& f, Sense sense, double margin);
  /// E(y) = 0, every entry.
  void add_equality(const std::string& name, const Expr& e);
  /// lower I <= X <= upper I for a symmetric X (one LMI per diagonal block).
  void add_eigen_bounds(const std::string& name, Var x, double lower, double upper);
  /// ||X_i||_2 <= bound for each diagonal block, as [[b I, X_i], [X_i^T, b I]] >= 0;
  /// bound is a number or a scalar variable.
  void add_norm_bound(const std::string& name, Var x, double bound);
  void add_norm_bound(const std::string& name, Var x, Var bound);
  /// Minimise the 1x1 expression (constant allowed).
  void minimize(const Expr& objective);

  int unknowns() const { return n_unknowns_; }
  int variable_count() const { return static_cast<int>(vars_.size()); }
  const std::string& name(Var v) const;
  std::vector<int> row_blocks(Var v) const;
  std::vector<int> col_blocks(Var v) const;
  /// Where the unknowns of v sit: (row, col, index into y); symmetric
  /// variables list the upper triangle (the mirror entry has the same index).
  std::vector<std::tuple<int, int, int>> layout(Var v) const;
  bool is_symmetric(Var v) const;

  /// Eliminates the equalities and builds G_b(z). Throws resbed::SolverError
  /// if the equalities are inconsistent (the message names them) or an LMI
  /// is not symmetric.
  CompiledProblem compile() const;

  /// Value of a variable at y.
  Eigen::MatrixXd value(Var v, const Eigen::VectorXd& y) const;
  /// Value of an expression at y (evaluated term by term, independent of compile()).
  Eigen::MatrixXd evaluate(const Expr& e, const Eigen::VectorXd& y) const;
  /// Objective c^T y + c0 at y (0 for feasibility problems).
  double objective_value(const Eigen::VectorXd& y) const;
  bool has_objective() const { return objective_.has_value(); }

  /// Independent check of y with Eigen: each LMI's slack
  /// lambda_min(G(y)) - margin >= -tol_rel * (1 + ||G||) where margins are
  /// positive it must even be >= -margin/2; equalities max|E(y)| <= tol_rel * (1 + ||E_0||).
  Verification verify(const Eigen::VectorXd& y, double tol_rel = 1e-7) const;

 private:
  struct Variable {
    std::string name;
    enum Kind { kSymmetric, kFull, kScalar } kind = kScalar;
    std::vector<int> rb, cb;
    int rows = 0, cols = 0;
    int offset = 0, count = 0;
    /// unknown k - offset -> (row, col); symmetric: upper entry (row <= col).
    std::vector<std::pair<int, int>> entries;
  };
  struct Constraint {
    std::string name;
    Expr e;
    bool equality = false;
    Sense sense = Sense::kNegative;
    double margin = 0.0;
  };
  Var add(Variable v);
  /// Coefficients of e in y: column k = vec(d e / d y_k); constant vec(E_0).
  void linearise(const Expr& e, Eigen::MatrixXd& coef, Eigen::VectorXd& constant) const;

  std::vector<Variable> vars_;
  std::vector<Constraint> cons_;
  std::optional<Expr> objective_;
  int n_unknowns_ = 0;
};

}  // namespace resbed::lmi
