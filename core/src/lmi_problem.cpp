// LMI modelling layer: expressions, variables, equality elimination, verification.
#include <Eigen/SVD>
#include <algorithm>
#include <limits>
#include <cmath>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"
#include "resbed/lmi/problem.hpp"

namespace resbed::lmi {

namespace {
std::string shape(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "x" + std::to_string(c); }
void require_same_shape(const Expr& a, const Expr& b, const char* op) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw Error(std::string("lmi: ") + op + " of a " + shape(a.rows(), a.cols()) + " and a " +
                shape(b.rows(), b.cols()) + " expression");
}
}  // namespace

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kInaccurate: return "inaccurate";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kUnbounded: return "unbounded";
    case SolveStatus::kFailed: return "failed";
  }
  return "?";
}

// ---------------------------------------------------------------- Expr
Expr::Expr(Eigen::MatrixXd constant) : constant_(std::move(constant)) {}
Expr Expr::zero(Eigen::Index rows, Eigen::Index cols) { return Expr(Eigen::MatrixXd::Zero(rows, cols)); }
Expr Expr::identity(Eigen::Index n, double scale) { return Expr(scale * Eigen::MatrixXd::Identity(n, n)); }

Expr Expr::transpose() const {
  Expr r(constant_.transpose());
  r.terms_.reserve(terms_.size());
  for (const auto& t : terms_) {
    Term u = t;
    if (t.scalar) {
      u.left = t.left.transpose();
    } else {  // (L X R)^T = R^T X^T L^T
      u.left = t.right.transpose();
      u.right = t.left.transpose();
      u.transposed = !t.transposed;
    }
    r.terms_.push_back(std::move(u));
  }
  return r;
}

Expr& Expr::operator+=(const Expr& o) {
  require_same_shape(*this, o, "sum");
  constant_ += o.constant_;
  terms_.insert(terms_.end(), o.terms_.begin(), o.terms_.end());
  return *this;
}
Expr& Expr::operator-=(const Expr& o) { return *this += -o; }

Expr operator*(double s, const Expr& e) {
  Expr r = e;
  r.constant_ *= s;
  for (auto& t : r.terms_) t.left *= s;
  return r;
}
Expr operator*(const Eigen::MatrixXd& m, const Expr& e) {
  if (m.cols() != e.rows())
    throw Error("lmi: product of a " + shape(m.rows(), m.cols()) + " matrix and a " + shape(e.rows(), e.cols()) +
                " expression");
  Expr r(m * e.constant_);
  for (const auto& t : e.terms_) {
    Expr::Term u = t;
    u.left = m * t.left;
    r.terms_.push_back(std::move(u));
  }
  return r;
}
Expr operator*(const Expr& e, const Eigen::MatrixXd& m) {
  if (e.cols() != m.rows())
    throw Error("lmi: product of a " + shape(e.rows(), e.cols()) + " expression and a " + shape(m.rows(), m.cols()) +
                " matrix");
  Expr r(e.constant_ * m);
  for (const auto& t : e.terms_) {
    Expr::Term u = t;
    if (t.scalar)
      u.left = t.left * m;
    else
      u.right = t.right * m;
    r.terms_.push_back(std::move(u));
  }
  return r;
}

Expr sym(const Expr& e) {
  if (e.rows() != e.cols()) throw Error("lmi: sym() of a non-square " + shape(e.rows(), e.cols()) + " expression");
  return e + e.transpose();
}

Expr blocks(const std::vector<std::vector<std::optional<Expr>>>& grid) {
  const size_t nr = grid.size();
  if (nr == 0) throw Error("lmi: blocks() of an empty grid");
  for (const auto& row : grid)
    if (row.size() != nr) throw Error("lmi: blocks() needs a square grid of blocks");
  auto block = [&](size_t i, size_t j) -> Expr {
    if (grid[i][j]) return *grid[i][j];
    if (i > j && grid[j][i]) return grid[j][i]->transpose();
    throw Error("lmi: blocks(): block (" + std::to_string(i) + "," + std::to_string(j) + ") is missing");
  };
  std::vector<Eigen::Index> rs(nr), cs(nr);
  for (size_t i = 0; i < nr; ++i) {
    rs[i] = block(i, i).rows();
    cs[i] = block(i, i).cols();
  }
  Eigen::Index R = 0, C = 0;
  std::vector<Eigen::Index> ro(nr), co(nr);
  for (size_t i = 0; i < nr; ++i) {
    ro[i] = R;
    co[i] = C;
    R += rs[i];
    C += cs[i];
  }
  Expr out = Expr::zero(R, C);
  for (size_t i = 0; i < nr; ++i)
    for (size_t j = 0; j < nr; ++j) {
      const Expr b = block(i, j);
      if (b.rows() != rs[i] || b.cols() != cs[j])
        throw Error("lmi: blocks(): block (" + std::to_string(i) + "," + std::to_string(j) + ") is " +
                    shape(b.rows(), b.cols()) + ", expected " + shape(rs[i], cs[j]));
      Eigen::MatrixXd Ei = Eigen::MatrixXd::Zero(R, rs[i]);
      Ei.middleRows(ro[i], rs[i]).setIdentity();
      Eigen::MatrixXd Ej = Eigen::MatrixXd::Zero(cs[j], C);
      Ej.middleCols(co[j], cs[j]).setIdentity();
      out += Ei * b * Ej;
    }
  return out;
}

// ---------------------------------------------------------------- Problem
Var Problem::add(Variable v) {
  v.offset = n_unknowns_;
  v.count = static_cast<int>(v.entries.size());
  n_unknowns_ += v.count;
  vars_.push_back(std::move(v));
  return Var{static_cast<int>(vars_.size()) - 1};
}

Var Problem::symmetric(const std::string& name, int n) { return symmetric(name, std::vector<int>{n}); }

Var Problem::symmetric(const std::string& name, const std::vector<int>& block_sizes) {
  Variable v;
  v.name = name;
  v.kind = Variable::kSymmetric;
  v.rb = v.cb = block_sizes;
  int o = 0;
  for (int s : block_sizes) {
    if (s <= 0) throw Error("lmi: variable " + name + ": block sizes must be positive");
    for (int j = 0; j < s; ++j)
      for (int i = 0; i <= j; ++i) v.entries.emplace_back(o + i, o + j);
    o += s;
  }
  v.rows = v.cols = o;
  return add(std::move(v));
}

Var Problem::full(const std::string& name, int rows, int cols) {
  return full(name, std::vector<int>{rows}, std::vector<int>{cols});
}

Var Problem::full(const std::string& name, const std::vector<int>& row_blocks, const std::vector<int>& col_blocks) {
  if (row_blocks.size() != col_blocks.size() || row_blocks.empty())
    throw Error("lmi: variable " + name + ": row and column block lists must have the same, positive length");
  Variable v;
  v.name = name;
  v.kind = Variable::kFull;
  v.rb = row_blocks;
  v.cb = col_blocks;
  int ro = 0, co = 0;
  for (size_t b = 0; b < row_blocks.size(); ++b) {
    if (row_blocks[b] <= 0 || col_blocks[b] <= 0)
      throw Error("lmi: variable " + name + ": block sizes must be positive");
    for (int j = 0; j < col_blocks[b]; ++j)
      for (int i = 0; i < row_blocks[b]; ++i) v.entries.emplace_back(ro + i, co + j);
    ro += row_blocks[b];
    co += col_blocks[b];
  }
  v.rows = ro;
  v.cols = co;
  return add(std::move(v));
}

Var Problem::scalar(const std::string& name) {
  Variable v;
  v.name = name;
  v.kind = Variable::kScalar;
  v.rb = v.cb = {1};
  v.rows = v.cols = 1;
  v.entries.emplace_back(0, 0);
  return add(std::move(v));
}

const std::string& Problem::name(Var v) const { return vars_.at(v.id).name; }
std::vector<int> Problem::row_blocks(Var v) const { return vars_.at(v.id).rb; }
std::vector<int> Problem::col_blocks(Var v) const { return vars_.at(v.id).cb; }
bool Problem::is_symmetric(Var v) const { return vars_.at(v.id).kind == Variable::kSymmetric; }
std::vector<std::tuple<int, int, int>> Problem::layout(Var v) const {
  const Variable& var = vars_.at(v.id);
  std::vector<std::tuple<int, int, int>> out;
  for (int k = 0; k < var.count; ++k) out.emplace_back(var.entries[k].first, var.entries[k].second, var.offset + k);
  return out;
}

Expr Problem::x(Var v) const {
  const Variable& var = vars_.at(v.id);
  Expr e = Expr::zero(var.rows, var.cols);
  Expr::Term t;
  t.var = v.id;
  if (var.kind == Variable::kScalar) {
    t.scalar = true;
    t.left = Eigen::MatrixXd::Ones(1, 1);
  } else {
    t.left = Eigen::MatrixXd::Identity(var.rows, var.rows);
    t.right = Eigen::MatrixXd::Identity(var.cols, var.cols);
  }
  e.terms_.push_back(std::move(t));
  return e;
}

Expr Problem::scaled(Var s, const Eigen::MatrixXd& m) const {
  const Variable& var = vars_.at(s.id);
  if (var.kind != Variable::kScalar) throw Error("lmi: scaled() needs a scalar variable, " + var.name + " is not");
  Expr e = Expr::zero(m.rows(), m.cols());
  Expr::Term t;
  t.var = s.id;
  t.scalar = true;
  t.left = m;
  e.terms_.push_back(std::move(t));
  return e;
}

void Problem::add_lmi(const std::string& name, const Expr& f, Sense sense, double margin) {
  if (f.rows() != f.cols() || f.rows() == 0)
    throw Error("lmi: LMI " + name + " is " + shape(f.rows(), f.cols()) + ", not square");
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw Error("lmi: LMI " + name + ": margin must be >= 0");
  for (const auto& t : f.terms_)
    if (t.var < 0 || t.var >= static_cast<int>(vars_.size()))
      throw Error("lmi: LMI " + name + " uses a variable of another problem");
  cons_.push_back({name, f, false, sense, margin});
}

void Problem::add_equality(const std::string& name, const Expr& e) {
  if (e.rows() == 0 || e.cols() == 0) throw Error("lmi: equality " + name + " is empty");
  cons_.push_back({name, e, true, Sense::kNegative, 0.0});
}

void Problem::add_eigen_bounds(const std::string& name, Var xv, double lower, double upper) {
  const Variable& var = vars_.at(xv.id);
  if (var.kind == Variable::kFull) throw Error("lmi: eigenvalue bounds on the full variable " + var.name);
  if (!(lower < upper)) throw Error("lmi: eigenvalue bounds " + name + ": need lower < upper");
  int o = 0;
  for (size_t b = 0; b < var.rb.size(); ++b) {
    const int s = var.rb[b];
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(s, var.rows);
    E.middleCols(o, s).setIdentity();
    const Expr Xb = E * x(xv) * E.transpose();
    const std::string suffix = var.rb.size() > 1 ? "[" + std::to_string(b + 1) + "]" : "";
    // X_b - lower I >= 0 and upper I - X_b >= 0.
    add_lmi(name + suffix + " lower", Xb - Expr::identity(s, lower), Sense::kPositive, 0.0);
    add_lmi(name + suffix + " upper", Expr::identity(s, upper) - Xb, Sense::kPositive, 0.0);
    o += s;
  }
}

namespace {
template <typename BoundFn>
void norm_bound_blocks(Problem& pb, const std::string& name, Var xv, const std::vector<int>& rb,
                       const std::vector<int>& cb, BoundFn bound) {
  int ro = 0, co = 0;
  const Expr X = pb.x(xv);
  for (size_t b = 0; b < rb.size(); ++b) {
    Eigen::MatrixXd Er = Eigen::MatrixXd::Zero(rb[b], X.rows());
    Er.middleCols(ro, rb[b]).setIdentity();
    Eigen::MatrixXd Ec = Eigen::MatrixXd::Zero(X.cols(), cb[b]);
    Ec.middleRows(co, cb[b]).setIdentity();
    const Expr Xb = Er * X * Ec;
    const std::string suffix = rb.size() > 1 ? "[" + std::to_string(b + 1) + "]" : "";
    pb.add_lmi(name + suffix, blocks({{bound(rb[b]), Xb}, {std::nullopt, bound(cb[b])}}), Sense::kPositive, 0.0);
    ro += rb[b];
    co += cb[b];
  }
}
}  // namespace

void Problem::add_norm_bound(const std::string& name, Var xv, double bound) {
  if (!(bound > 0)) throw Error("lmi: norm bound " + name + " must be positive");
  norm_bound_blocks(*this, name, xv, vars_.at(xv.id).rb, vars_.at(xv.id).cb,
                    [&](int s) { return Expr::identity(s, bound); });
}

void Problem::add_norm_bound(const std::string& name, Var xv, Var bound) {
  norm_bound_blocks(*this, name, xv, vars_.at(xv.id).rb, vars_.at(xv.id).cb,
                    [&](int s) { return scaled(bound, Eigen::MatrixXd::Identity(s, s)); });
}

void Problem::minimize(const Expr& objective) {
  if (objective.rows() != 1 || objective.cols() != 1) throw Error("lmi: the objective must be 1x1");
  objective_ = objective;
}

void Problem::linearise(const Expr& e, Eigen::MatrixXd& coef, Eigen::VectorXd& constant) const {
  const Eigen::Index R = e.rows(), C = e.cols();
  coef = Eigen::MatrixXd::Zero(R * C, n_unknowns_);
  constant = Eigen::Map<const Eigen::VectorXd>(e.constant().data(), R * C);
  Eigen::MatrixXd d(R, C);
  for (const auto& t : e.terms()) {
    const Variable& v = vars_.at(t.var);
    for (int k = 0; k < v.count; ++k) {
      const auto [a, b] = v.entries[k];
      if (t.scalar) {
        d = t.left;
      } else {
        const int p = t.transposed ? b : a, q = t.transposed ? a : b;
        d.noalias() = t.left.col(p) * t.right.row(q);
        if (v.kind == Variable::kSymmetric && a != b) d.noalias() += t.left.col(q) * t.right.row(p);
      }
      coef.col(v.offset + k) += Eigen::Map<const Eigen::VectorXd>(d.data(), R * C);
    }
  }
}

CompiledProblem Problem::compile() const {
  CompiledProblem cp;
  const int K = n_unknowns_;
  // Equalities: A_eq y = b_eq.
  std::vector<const Constraint*> eqs;
  for (const auto& c : cons_)
    if (c.equality) eqs.push_back(&c);
  if (eqs.empty()) {
    cp.y0 = Eigen::VectorXd::Zero(K);
    cp.N = Eigen::MatrixXd::Identity(K, K);
  } else {
    std::vector<Eigen::MatrixXd> coefs(eqs.size());
    std::vector<Eigen::VectorXd> consts(eqs.size());
    Eigen::Index m = 0;
    for (size_t i = 0; i < eqs.size(); ++i) {
      linearise(eqs[i]->e, coefs[i], consts[i]);
      m += coefs[i].rows();
    }
    Eigen::MatrixXd Aeq(m, K);
    Eigen::VectorXd beq(m);
    std::vector<size_t> owner(m);
    m = 0;
    for (size_t i = 0; i < eqs.size(); ++i) {
      Aeq.middleRows(m, coefs[i].rows()) = coefs[i];
      beq.segment(m, coefs[i].rows()) = -consts[i];
      for (Eigen::Index r = 0; r < coefs[i].rows(); ++r) owner[m + r] = i;
      m += coefs[i].rows();
    }
    Eigen::BDCSVD<Eigen::MatrixXd> svd(Aeq, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const double smax = svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
    svd.setThreshold(1e-10);
    const int rank = smax > 0 ? static_cast<int>(svd.rank()) : 0;
    cp.y0 = rank > 0 ? Eigen::VectorXd(svd.solve(beq)) : Eigen::VectorXd::Zero(K);
    cp.N = svd.matrixV().rightCols(K - rank);
    const Eigen::VectorXd res = Aeq * cp.y0 - beq;
    Eigen::Index worst = 0;
    const double rmax = res.size() ? res.cwiseAbs().maxCoeff(&worst) : 0.0;
    if (rmax > 1e-9 * (1.0 + beq.cwiseAbs().maxCoeff())) {
      std::ostringstream os;
      os << "lmi: the equalities are inconsistent (residual " << rmax << " in equality '" << eqs[owner[worst]]->name
         << "')";
      throw SolverError(os.str());
    }
  }
  // LMIs, normalised to G(z) >= margin I.
  for (const auto& c : cons_) {
    if (c.equality) continue;
    Eigen::MatrixXd coef;
    Eigen::VectorXd cst;
    linearise(c.e, coef, cst);
    const int s = static_cast<int>(c.e.rows());
    // Symmetry of every coefficient: entry (i,j) against (j,i).
    double asym = 0.0, scale = 1.0;
    for (int j = 0; j < s; ++j)
      for (int i = 0; i < j; ++i) {
        asym = std::max(asym, (coef.row(i + j * s) - coef.row(j + i * s)).cwiseAbs().maxCoeff());
        asym = std::max(asym, std::abs(cst(i + j * s) - cst(j + i * s)));
      }
    if (coef.size()) scale += coef.cwiseAbs().maxCoeff();
    scale += cst.size() ? cst.cwiseAbs().maxCoeff() : 0.0;
    if (asym > 1e-9 * scale)
      throw SolverError("lmi: LMI '" + c.name + "' is not symmetric (asymmetry " + std::to_string(asym) + ")");
    const double sign = c.sense == Sense::kNegative ? -1.0 : 1.0;
    CompiledBlock b;
    b.name = c.name;
    b.size = s;
    b.margin = c.margin;
    const Eigen::VectorXd g0 = sign * (cst + coef * cp.y0);
    b.g0 = Eigen::Map<const Eigen::MatrixXd>(g0.data(), s, s);
    b.g0 = 0.5 * (b.g0 + b.g0.transpose()).eval();
    b.coef = sign * coef * cp.N;
    cp.blocks.push_back(std::move(b));
  }
  // Objective.
  cp.c = Eigen::VectorXd::Zero(cp.N.cols());
  if (objective_) {
    Eigen::MatrixXd coef;
    Eigen::VectorXd cst;
    linearise(*objective_, coef, cst);
    const Eigen::VectorXd cy = coef.row(0).transpose();
    cp.c = cp.N.transpose() * cy;
    cp.c0 = cst(0) + cy.dot(cp.y0);
  }
  return cp;
}

Eigen::MatrixXd Problem::value(Var v, const Eigen::VectorXd& y) const {
  const Variable& var = vars_.at(v.id);
  if (y.size() != n_unknowns_) throw Error("lmi: value(): y has the wrong size");
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(var.rows, var.cols);
  for (int k = 0; k < var.count; ++k) {
    const auto [a, b] = var.entries[k];
    X(a, b) = y(var.offset + k);
    if (var.kind == Variable::kSymmetric) X(b, a) = y(var.offset + k);
  }
  return X;
}

Eigen::MatrixXd Problem::evaluate(const Expr& e, const Eigen::VectorXd& y) const {
  Eigen::MatrixXd out = e.constant();
  for (const auto& t : e.terms()) {
    const Eigen::MatrixXd X = value(Var{t.var}, y);
    if (t.scalar)
      out += X(0, 0) * t.left;
    else if (t.transposed)
      out += t.left * X.transpose() * t.right;
    else
      out += t.left * X * t.right;
  }
  return out;
}

double Problem::objective_value(const Eigen::VectorXd& y) const {
  return objective_ ? evaluate(*objective_, y)(0, 0) : 0.0;
}

Verification Problem::verify(const Eigen::VectorXd& y, double tol_rel) const {
  Verification v;
  v.passed = true;
  if (y.size() != n_unknowns_ || !y.allFinite()) {
    v.passed = false;
    v.checks.push_back({"solution vector", false, -INFINITY, 0.0, false});
    return v;
  }
  for (const auto& c : cons_) {
    const Eigen::MatrixXd F = evaluate(c.e, y);
    ConstraintCheck ch;
    ch.name = c.name;
    ch.equality = c.equality;
    if (c.equality) {
      ch.slack = -F.cwiseAbs().maxCoeff();
      ch.required = -tol_rel * (1.0 + c.e.constant().cwiseAbs().maxCoeff());
    } else {
      Eigen::MatrixXd G = (c.sense == Sense::kNegative ? -1.0 : 1.0) * F;
      G = 0.5 * (G + G.transpose()).eval();
      const Eigen::VectorXd eigenvalues_G = dense::self_adjoint_eigenvalues(G, Eigen::EigenvaluesOnly);
      ch.slack = eigenvalues_G(0) - c.margin;
      const double norm = eigenvalues_G.cwiseAbs().maxCoeff();
      ch.required = c.margin > 0 ? -0.5 * c.margin : -tol_rel * (1.0 + norm);
    }
    ch.passed = ch.slack >= ch.required;
    v.passed = v.passed && ch.passed;
    v.checks.push_back(ch);
  }
  return v;
}

double Verification::min_slack_over_required() const {
  double s = std::numeric_limits<double>::infinity();
  for (const auto& c : checks) s = std::min(s, c.slack - c.required);
  return s;
}

std::string Verification::summary() const {
  std::ostringstream os;
  int failed = 0;
  for (const auto& c : checks)
    if (!c.passed) {
      os << (failed++ ? "\n" : "") << (c.equality ? "equality '" : "LMI '") << c.name << "' violated: slack " << c.slack
         << " < required " << c.required;
    }
  if (!failed) os << "all " << checks.size() << " constraints hold";
  return os.str();
}

}  // namespace resbed::lmi
