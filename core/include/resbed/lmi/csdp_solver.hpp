/// @file csdp_solver.hpp
/// CSDP 6.2 backend of the LMI layer (libsdp, dual form).
///
/// CSDP solves   min a^T z  s.t.  Z = sum_j z_j A_j - C >= 0   (the dual of
/// max tr(C X) s.t. tr(A_j X) = a_j, X >= 0). A compiled problem
/// (problem.hpp), G_b(z) = G_b0 + sum_j z_j G_bj >= margin_b I, maps to one
/// CSDP block per LMI with A_j|_b = G_bj and C|_b = margin_b I - G_b0, and
/// a = c. Unknowns z_j that appear in no LMI are fixed at 0 when c_j = 0
/// and make the problem unbounded otherwise (CSDP itself would fail on a
/// zero constraint matrix).
///
/// Return codes of easy_sdp -> SolveStatus:
///   0 -> kSolved;  1 (primal infeasible = our objective unbounded) -> kUnbounded;
///   2 (dual infeasible = the LMIs have no solution) -> kInfeasible;
///   3 (partial success, near optimal) -> kInaccurate;
///   4 max iterations, 5/6 stuck at the edge of (primal/dual) feasibility,
///   7 lack of progress, 8 X, Z or O singular, 9 NaN/Inf -> kFailed,
///   except that a failed run whose point still verifies is reported as kInaccurate.
///
/// The library is kept quiet and independent of ./param.csdp by defining
/// initparams() here (it overrides libsdp's, see docs/lmi.md): printlevel 0
/// and the options below. CSDP is not re-entrant; calls are serialised.
#pragma once

#include "resbed/lmi/problem.hpp"

namespace resbed::lmi {

struct CsdpOptions {
  int max_iterations = 100;
  double tolerance = 1e-8;         ///< axtol, atytol and objtol
  bool perturb_objective = false;  ///< CSDP's perturbobj (default off)
};

/// Solves the compiled problem. The returned Solution holds the full y = y0 + N z.
/// Throws resbed::SolverError for inputs CSDP cannot take (non-finite data).
Solution solve_csdp(const CompiledProblem& cp, const CsdpOptions& options = {});

/// compile() + solve_csdp(). The status of a point that fails pb.verify() is
/// never kSolved: it becomes kFailed (see also solve_and_verify in design.hpp).
Solution solve_csdp(const Problem& pb, const CsdpOptions& options = {});

}  // namespace resbed::lmi
