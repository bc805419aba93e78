// CSDP backend of the LMI layer. See resbed/lmi/csdp_solver.hpp.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>

#include "resbed/errors.hpp"
#include "resbed/lmi/csdp_solver.hpp"

extern "C" {
#include <csdp/declarations.h>
}

namespace {
std::mutex g_csdp_mutex;              // CSDP is not re-entrant
resbed::lmi::CsdpOptions g_options;   // read by initparams() below, under g_csdp_mutex
}  // namespace

/// Overrides libsdp's initparams(): CSDP's defaults (CSDP 6.2 User's Guide),
/// without reading ./param.csdp, printlevel 0.
extern "C" void initparams(struct paramstruc* params, int* pprintlevel) {
  params->axtol = g_options.tolerance;
  params->atytol = g_options.tolerance;
  params->objtol = g_options.tolerance;
  params->pinftol = 1.0e8;
  params->dinftol = 1.0e8;
  params->maxiter = g_options.max_iterations;
  params->minstepfrac = 0.90;
  params->maxstepfrac = 0.97;
  params->minstepp = 1.0e-8;
  params->minstepd = 1.0e-8;
  params->usexzgap = 1;
  params->tweakgap = 0;
  params->affine = 0;
  params->perturbobj = g_options.perturb_objective ? 1.0 : 0.0;
  params->fastmode = 0;
  *pprintlevel = 0;
}

namespace resbed::lmi {

namespace {

const char* csdp_message(int code) {
  switch (code) {
    case 0: return "optimal";
    case 1: return "primal infeasible (the objective is unbounded below)";
    case 2: return "dual infeasible (the LMIs have no solution)";
    case 3: return "partial success: near optimal";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at the edge of primal feasibility";
    case 6: return "stuck at the edge of dual feasibility";
    case 7: return "lack of progress";
    case 8: return "X, Z or O singular";
    case 9: return "NaN or Inf values detected";
    default: return "unknown CSDP return code";
  }
}

template <typename T>
T* alloc(size_t n) {
  void* p = std::calloc(n, sizeof(T));
  if (!p) throw std::bad_alloc();
  return static_cast<T*>(p);
}

/// Owns every CSDP allocation of one solve. Until initsoln() has run, the
/// inputs are freed by hand; afterwards free_prob() frees inputs and outputs.
struct CsdpData {
  int n = 0, k = 0;
  blockmatrix C{0, nullptr};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{0, nullptr}, Z{0, nullptr};
  double* y = nullptr;
  bool solution_allocated = false;

  ~CsdpData() {
    if (solution_allocated) {
      free_prob(n, k, C, a, constraints, X, y, Z);
      return;
    }
    if (C.blocks) {
      for (int b = 1; b <= C.nblocks; ++b) std::free(C.blocks[b].data.mat);
      std::free(C.blocks);
    }
    std::free(a);
    if (constraints) {
      for (int j = 1; j <= k; ++j) {
        sparseblock* p = constraints[j].blocks;
        while (p) {
          sparseblock* next = p->next;
          std::free(p->entries);
          std::free(p->iindices);
          std::free(p->jindices);
          std::free(p);
          p = next;
        }
      }
      std::free(constraints);
    }
  }
};

}  // namespace

Solution solve_csdp(const CompiledProblem& cp, const CsdpOptions& options) {
  const int nz = cp.reduced();
  Solution sol;
  sol.y = cp.y0;
  // Validate before CSDP sees anything (it exit()s on some bad inputs).
  if (cp.blocks.empty()) throw SolverError("csdp: the problem has no LMI");
  for (const auto& b : cp.blocks) {
    if (b.size <= 0 || b.g0.rows() != b.size || b.coef.rows() != b.size * b.size || b.coef.cols() != nz)
      throw SolverError("csdp: LMI '" + b.name + "' has inconsistent sizes");
    if (!b.g0.allFinite() || !b.coef.allFinite() || !std::isfinite(b.margin))
      throw SolverError("csdp: LMI '" + b.name + "' has non-finite data");
  }
  if (!cp.c.allFinite() || cp.c.size() != nz) throw SolverError("csdp: non-finite or mis-sized objective");

  // Which z_j appear in some LMI (after dropping numerical dust).
  std::vector<double> drop(cp.blocks.size());
  for (size_t b = 0; b < cp.blocks.size(); ++b) {
    const double m = cp.blocks[b].coef.size() ? cp.blocks[b].coef.cwiseAbs().maxCoeff() : 0.0;
    drop[b] = 1e-13 * m;
  }
  std::vector<int> solver_index(nz, 0);  // z_j -> CSDP's 1-based y index, 0 = absent
  int k = 0;
  for (int j = 0; j < nz; ++j) {
    bool used = false;
    for (size_t b = 0; b < cp.blocks.size() && !used; ++b)
      used = (cp.blocks[b].coef.col(j).cwiseAbs().array() > drop[b]).any();
    if (used) {
      solver_index[j] = ++k;
    } else if (cp.c(j) != 0.0) {
      sol.status = SolveStatus::kUnbounded;
      sol.solver_message = "an unknown with a nonzero objective coefficient appears in no LMI";
      sol.objective = -INFINITY;
      return sol;
    }
  }
  if (k == 0) throw SolverError("csdp: no unknown appears in any LMI");

  std::lock_guard<std::mutex> lock(g_csdp_mutex);
  g_options = options;
  CsdpData d;
  d.k = k;
  const int nb = static_cast<int>(cp.blocks.size());
  d.C.nblocks = nb;
  d.C.blocks = alloc<blockrec>(nb + 1);
  for (int b = 1; b <= nb; ++b) {
    const CompiledBlock& blk = cp.blocks[b - 1];
    const int s = blk.size;
    d.n += s;
    d.C.blocks[b].blocksize = s;
    if (s == 1) {
      d.C.blocks[b].blockcategory = DIAG;
      d.C.blocks[b].data.vec = alloc<double>(2);
      d.C.blocks[b].data.vec[1] = blk.margin - blk.g0(0, 0);
    } else {
      d.C.blocks[b].blockcategory = MATRIX;
      d.C.blocks[b].data.mat = alloc<double>(static_cast<size_t>(s) * s);
      for (int j = 0; j < s; ++j)
        for (int i = 0; i < s; ++i)
          d.C.blocks[b].data.mat[static_cast<size_t>(j) * s + i] = (i == j ? blk.margin : 0.0) - blk.g0(i, j);
    }
  }
  d.a = alloc<double>(k + 1);
  d.constraints = alloc<constraintmatrix>(k + 1);
  for (int j = 0; j < nz; ++j) {
    const int cj = solver_index[j];
    if (!cj) continue;
    d.a[cj] = cp.c(j);
    // Blocks in ascending order: insert at the head from the last block down.
    for (int b = nb; b >= 1; --b) {
      const CompiledBlock& blk = cp.blocks[b - 1];
      const int s = blk.size;
      int count = 0;
      for (int jj = 0; jj < s; ++jj)
        for (int ii = 0; ii <= jj; ++ii)
          if (std::abs(blk.coef(ii + jj * s, j)) > drop[b - 1]) ++count;
      if (!count) continue;
      sparseblock* p = alloc<sparseblock>(1);
      p->next = d.constraints[cj].blocks;
      d.constraints[cj].blocks = p;
      p->blocknum = b;
      p->blocksize = s;
      p->constraintnum = cj;
      p->issparse = 1;
      p->numentries = count;
      p->entries = alloc<double>(count + 1);
      p->iindices = alloc<int>(count + 1);
      p->jindices = alloc<int>(count + 1);
      int e = 0;
      for (int jj = 0; jj < s; ++jj)
        for (int ii = 0; ii <= jj; ++ii) {
          const double v = blk.coef(ii + jj * s, j);
          if (std::abs(v) <= drop[b - 1]) continue;
          ++e;
          p->entries[e] = v;
          p->iindices[e] = ii + 1;
          p->jindices[e] = jj + 1;
        }
    }
  }

  initsoln(d.n, d.k, d.C, d.a, d.constraints, &d.X, &d.y, &d.Z);
  d.solution_allocated = true;
  double pobj = 0.0, dobj = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const int code = easy_sdp(d.n, d.k, d.C, d.a, d.constraints, 0.0, &d.X, &d.y, &d.Z, &pobj, &dobj);
  sol.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sol.solver_code = code;
  sol.solver_message = csdp_message(code);
  switch (code) {
    case 0: sol.status = SolveStatus::kSolved; break;
    case 1: sol.status = SolveStatus::kUnbounded; break;
    case 2: sol.status = SolveStatus::kInfeasible; break;
    case 3: sol.status = SolveStatus::kInaccurate; break;
    default: sol.status = SolveStatus::kFailed; break;
  }
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
  for (int j = 0; j < nz; ++j)
    if (solver_index[j]) z(j) = d.y[solver_index[j]];
  sol.y = cp.y0 + cp.N * z;
  sol.objective = cp.c.dot(z) + cp.c0;
  if (sol.status == SolveStatus::kUnbounded) sol.objective = -INFINITY;
  return sol;
}

Solution solve_csdp(const Problem& pb, const CsdpOptions& options) {
  Solution sol = solve_csdp(pb.compile(), options);
  if (sol.status == SolveStatus::kSolved || sol.status == SolveStatus::kInaccurate ||
      sol.status == SolveStatus::kFailed) {
    const bool ok = pb.verify(sol.y).passed;
    if (sol.status == SolveStatus::kSolved && !ok) {
      sol.status = SolveStatus::kFailed;
      sol.solver_message += "; the point fails verification";
    } else if (sol.status == SolveStatus::kFailed && ok) {
      sol.status = SolveStatus::kInaccurate;
      sol.solver_message += "; the point still verifies";
    }
  }
  if (pb.has_objective() && std::isfinite(sol.objective)) sol.objective = pb.objective_value(sol.y);
  return sol;
}

}  // namespace resbed::lmi
