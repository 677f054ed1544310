// make_float_gmres: restarted GMRES with a single-precision Krylov basis behind SUNDIALS's
// generic linear-solver interface (so KINSOL and KrylovSolver take it like SPGMR).
//
// One cycle, with V the float basis, H the (l+1) x l Hessenberg matrix, M the right
// preconditioner and S1, S2 the scaling (identity when absent):
//   r = S1 (b - A x),  beta = ||r||,  v_0 = r / beta
//   w = S1 A M^{-1} S2^{-1} v_j, classical Gram-Schmidt against v_0..v_j (double sums over the
//   float basis, a second pass when the norm drops by 1000 as in SUNDIALS), v_{j+1} = w / h
//   Givens rotations on H; |g_{j+1}| is the residual estimate
//   x += M^{-1} S2^{-1} V y with H y = g.
// The next cycle starts from the true residual, so rounding of the float basis does not
// accumulate across cycles. A cycle that claims more than 1e5 of reduction is checked against
// the true residual (one more A x) before success is returned, and so is the last cycle; the
// reported norm is then the true one.
#include "aerohopf/sundials/float_gmres.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "aerohopf/core/error.hpp"
#include "aerohopf/sundials/nvector.hpp"

namespace aerohopf::sundials {

namespace {

constexpr sunindextype kChunk = 1024;   // elements per block of the fused basis loops (fits L1)
constexpr double kReorthFactor = 1000;  // a second Gram-Schmidt pass when ||w|| drops by this
constexpr double kTrusted = 1e-5;       // residual reductions per cycle the float estimate is trusted to

struct FloatGmres {
  sunindextype n = 0;
  int maxl = 0, max_restarts = 0, pretype = SUN_PREC_NONE;
  void* a_data = nullptr;
  SUNATimesFn atimes = nullptr;
  void* p_data = nullptr;
  SUNPSetupFn psetup = nullptr;
  SUNPSolveFn psolve = nullptr;
  N_Vector s1 = nullptr, s2 = nullptr;  // not owned
  bool zero_guess = false;
  std::vector<float> basis;                   // (maxl + 1) x n
  N_Vector w = nullptr, z = nullptr;          // double work vectors
  std::vector<double> hess, cs, sn, g, y, h;  // H column-major (maxl + 1) x maxl
  int iters = 0;
  double resnorm = 0.0;
  long last_flag = 0;

  float* v(int j) { return basis.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(n); }
  double& H(int i, int j) { return hess[static_cast<std::size_t>(j) * (maxl + 1) + i]; }
};

FloatGmres& content(SUNLinearSolver s) { return *static_cast<FloatGmres*>(s->content); }

bool uses_prec(const FloatGmres& c) { return c.pretype != SUN_PREC_NONE && c.psolve != nullptr; }

double norm2(const double* x, sunindextype n) {
  double s[4] = {0, 0, 0, 0};
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4)
    for (int k = 0; k < 4; ++k) s[k] += x[i + k] * x[i + k];
  for (; i < n; ++i) s[0] += x[i] * x[i];
  return std::sqrt((s[0] + s[1]) + (s[2] + s[3]));
}

// dots[i] = <w, v_i>, i < k, reading w once per chunk.
void dot_multi(FloatGmres& c, int k, const double* w, double* dots) {
  std::fill(dots, dots + k, 0.0);
  for (sunindextype j0 = 0; j0 < c.n; j0 += kChunk) {
    const sunindextype m = std::min(kChunk, c.n - j0);
    const double* wj = w + j0;
    for (int i = 0; i < k; ++i) {
      const float* vi = c.v(i) + j0;
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      sunindextype j = 0;
      for (; j + 4 <= m; j += 4) {
        s0 += wj[j] * vi[j];
        s1 += wj[j + 1] * vi[j + 1];
        s2 += wj[j + 2] * vi[j + 2];
        s3 += wj[j + 3] * vi[j + 3];
      }
      for (; j < m; ++j) s0 += wj[j] * vi[j];
      dots[i] += (s0 + s1) + (s2 + s3);
    }
  }
}

// w += sign * sum_{i<k} coef[i] v_i.
void axpy_multi(FloatGmres& c, int k, const double* coef, double sign, double* w) {
  for (sunindextype j0 = 0; j0 < c.n; j0 += kChunk) {
    const sunindextype m = std::min(kChunk, c.n - j0);
    double* wj = w + j0;
    for (int i = 0; i < k; ++i) {
      const float* vi = c.v(i) + j0;
      const double a = sign * coef[i];
      for (sunindextype j = 0; j < m; ++j) wj[j] += a * vi[j];
    }
  }
}

void scale_by(N_Vector s, double* x, sunindextype n, bool divide) {
  if (s == nullptr) return;
  const double* d = N_VGetArrayPointer(s);
  if (divide) {
    for (sunindextype i = 0; i < n; ++i) x[i] /= d[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) x[i] *= d[i];
  }
}

int atimes_flag(int status) { return status < 0 ? SUNLS_ATIMES_FAIL_UNREC : SUNLS_ATIMES_FAIL_REC; }
int psolve_flag(int status) { return status < 0 ? SUNLS_PSOLVE_FAIL_UNREC : SUNLS_PSOLVE_FAIL_REC; }

// out = M^{-1} S2^{-1} in (in is overwritten when scaled); out may not alias in.
int apply_right(FloatGmres& c, N_Vector in, N_Vector out, double tol) {
  scale_by(c.s2, N_VGetArrayPointer(in), c.n, true);
  if (!uses_prec(c)) {
    N_VScale(1.0, in, out);
    return 0;
  }
  const int st = c.psolve(c.p_data, in, out, tol, SUN_PREC_RIGHT);
  return st == 0 ? 0 : psolve_flag(st);
}

// --- the generic operations ---

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int set_atimes(SUNLinearSolver s, void* a_data, SUNATimesFn atimes) {
  content(s).a_data = a_data;
  content(s).atimes = atimes;
  return SUNLS_SUCCESS;
}

int set_preconditioner(SUNLinearSolver s, void* p_data, SUNPSetupFn psetup, SUNPSolveFn psolve) {
  content(s).p_data = p_data;
  content(s).psetup = psetup;
  content(s).psolve = psolve;
  return SUNLS_SUCCESS;
}

int set_scaling(SUNLinearSolver s, N_Vector s1, N_Vector s2) {
  content(s).s1 = s1;
  content(s).s2 = s2;
  return SUNLS_SUCCESS;
}

int set_zero_guess(SUNLinearSolver s, booleantype onoff) {
  content(s).zero_guess = onoff != SUNFALSE;
  return SUNLS_SUCCESS;
}

int initialize(SUNLinearSolver s) {
  FloatGmres& c = content(s);
  c.last_flag = (c.atimes == nullptr) ? SUNLS_ATIMES_NULL : SUNLS_SUCCESS;
  if (c.pretype != SUN_PREC_NONE && c.psolve == nullptr) c.last_flag = SUNLS_PSOLVE_NULL;
  return static_cast<int>(c.last_flag);
}

int setup(SUNLinearSolver s, SUNMatrix) {
  FloatGmres& c = content(s);
  c.last_flag = SUNLS_SUCCESS;
  if (c.pretype != SUN_PREC_NONE && c.psetup != nullptr) {
    const int st = c.psetup(c.p_data);
    if (st != 0) c.last_flag = st < 0 ? SUNLS_PSET_FAIL_UNREC : SUNLS_PSET_FAIL_REC;
  }
  return static_cast<int>(c.last_flag);
}

// Solves the upper-triangular l x l system of the rotated H for y (H y = g).
bool back_substitute(FloatGmres& c, int l) {
  for (int i = l - 1; i >= 0; --i) {
    double t = c.g[i];
    for (int j = i + 1; j < l; ++j) t -= c.H(i, j) * c.y[j];
    if (c.H(i, i) == 0.0) return false;
    c.y[i] = t / c.H(i, i);
  }
  return true;
}

// Kept whole, as SPGMR's solve: the restarts and the Arnoldi loop share the basis, the Givens
// rotations and the early returns of a SUNLS flag.
int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype delta) {
  FloatGmres& c = content(s);
  const bool zero_guess = c.zero_guess;
  c.zero_guess = false;  // as SPGMR: one solve only
  c.iters = 0;
  c.resnorm = 0.0;
  if (c.atimes == nullptr) return static_cast<int>(c.last_flag = SUNLS_ATIMES_NULL);
  const sunindextype n = c.n;
  double* xd = N_VGetArrayPointer(x);
  double* wd = N_VGetArrayPointer(c.w);
  double* zd = N_VGetArrayPointer(c.z);
  const double* bd = N_VGetArrayPointer(b);
  const bool x_zero = zero_guess || N_VMaxNorm(x) == 0.0;
  if (zero_guess) N_VConst(0.0, x);
  double beta0 = 0.0;
  for (int cycle = 0;; ++cycle) {
    // r = S1 (b - A x), into w
    if (cycle == 0 && x_zero) {
      std::copy(bd, bd + n, wd);
    } else {
      const int st = c.atimes(c.a_data, x, c.w);
      if (st != 0) return static_cast<int>(c.last_flag = atimes_flag(st));
      for (sunindextype i = 0; i < n; ++i) wd[i] = bd[i] - wd[i];
    }
    scale_by(c.s1, wd, n, false);
    const double beta = norm2(wd, n);
    if (cycle == 0) beta0 = beta;
    c.resnorm = beta;
    if (beta <= delta) return static_cast<int>(c.last_flag = SUNLS_SUCCESS);
    if (cycle > c.max_restarts) break;
    {
      float* v0 = c.v(0);
      const double inv = 1.0 / beta;
      for (sunindextype i = 0; i < n; ++i) v0[i] = static_cast<float>(wd[i] * inv);
    }
    std::fill(c.g.begin(), c.g.end(), 0.0);
    c.g[0] = beta;
    int l = 0;
    bool converged = false;
    while (l < c.maxl) {
      // w = S1 A M^{-1} S2^{-1} v_l
      const float* vl = c.v(l);
      for (sunindextype i = 0; i < n; ++i) zd[i] = vl[i];
      int st = apply_right(c, c.z, c.w, delta);
      if (st != 0) return static_cast<int>(c.last_flag = st);
      st = c.atimes(c.a_data, c.w, c.z);
      if (st != 0) return static_cast<int>(c.last_flag = atimes_flag(st));
      scale_by(c.s1, zd, n, false);
      ++c.iters;
      // classical Gram-Schmidt against v_0..v_l
      const int k = l + 1;
      const double norm_before = norm2(zd, n);
      dot_multi(c, k, zd, c.h.data());
      axpy_multi(c, k, c.h.data(), -1.0, zd);
      double hn = norm2(zd, n);
      for (int i = 0; i < k; ++i) c.H(i, l) = c.h[i];
      if (kReorthFactor * hn < norm_before) {
        dot_multi(c, k, zd, c.h.data());
        axpy_multi(c, k, c.h.data(), -1.0, zd);
        for (int i = 0; i < k; ++i) c.H(i, l) += c.h[i];
        hn = norm2(zd, n);
      }
      c.H(k, l) = hn;
      // previous rotations, then a new one zeroing H(l+1, l)
      for (int i = 0; i < l; ++i) {
        const double a = c.H(i, l), bb = c.H(i + 1, l);
        c.H(i, l) = c.cs[i] * a - c.sn[i] * bb;
        c.H(i + 1, l) = c.sn[i] * a + c.cs[i] * bb;
      }
      const double a = c.H(l, l), bb = c.H(k, l);
      const double r = std::hypot(a, bb);
      if (r == 0.0) return static_cast<int>(c.last_flag = SUNLS_QRFACT_FAIL);
      c.cs[l] = a / r;
      c.sn[l] = -bb / r;
      c.H(l, l) = r;
      c.H(k, l) = 0.0;
      c.g[k] = c.sn[l] * c.g[l];
      c.g[l] = c.cs[l] * c.g[l];
      c.resnorm = std::abs(c.g[k]);
      l = k;
      if (c.resnorm <= delta || hn == 0.0) {
        converged = true;
        break;
      }
      if (l < c.maxl) {
        float* vk = c.v(k);
        const double inv = 1.0 / hn;
        for (sunindextype i = 0; i < n; ++i) vk[i] = static_cast<float>(zd[i] * inv);
      }
    }
    // x += M^{-1} S2^{-1} V y
    if (!back_substitute(c, l)) return static_cast<int>(c.last_flag = SUNLS_QRSOL_FAIL);
    std::fill(wd, wd + n, 0.0);
    axpy_multi(c, l, c.y.data(), 1.0, wd);
    const int st = apply_right(c, c.w, c.z, delta);
    if (st != 0) return static_cast<int>(c.last_flag = st);
    for (sunindextype i = 0; i < n; ++i) xd[i] += zd[i];
    // The estimate |g_l| is as good as the Arnoldi relation, A V = V H to about 1e-7 with a
    // float basis: a reduction past kTrusted is confirmed by the true residual (next cycle's start).
    if (converged && delta >= kTrusted * beta) return static_cast<int>(c.last_flag = SUNLS_SUCCESS);
  }
  c.last_flag = c.resnorm < beta0 ? SUNLS_RES_REDUCED : SUNLS_CONV_FAIL;
  return static_cast<int>(c.last_flag);
}

int num_iters(SUNLinearSolver s) { return content(s).iters; }
realtype res_norm(SUNLinearSolver s) { return content(s).resnorm; }
sunindextype last_flag(SUNLinearSolver s) { return static_cast<sunindextype>(content(s).last_flag); }

int space(SUNLinearSolver s, long* lenrw, long* leniw) {
  const FloatGmres& c = content(s);
  const long m = c.maxl;
  *lenrw = static_cast<long>(c.basis.size() / 2) + 2 * static_cast<long>(c.n) + (m + 1) * m + 5 * m + 2;
  *leniw = 8;
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  if (s->content != nullptr) {
    FloatGmres* c = static_cast<FloatGmres*>(s->content);
    if (c->w != nullptr) N_VDestroy(c->w);
    if (c->z != nullptr) N_VDestroy(c->z);
    delete c;
    s->content = nullptr;
  }
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_float_gmres(N_Vector tmpl, int pretype, int maxl, SUNContext ctx) {
  AEROHOPF_CHECK(tmpl != nullptr, "make_float_gmres: no template vector");
  if (N_VGetVectorID(tmpl) != SUNDIALS_NVEC_SERIAL)
    fail("make_float_gmres: serial N_Vectors only (got vector id {})", static_cast<int>(N_VGetVectorID(tmpl)));
  if (maxl < 1) fail("make_float_gmres: Krylov dimension {} must be positive", maxl);
  if (pretype != SUN_PREC_NONE && pretype != SUN_PREC_RIGHT)
    fail("make_float_gmres: only right preconditioning or none (pretype {})", pretype);
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) fail("make_float_gmres: SUNLinSolNewEmpty failed");
  auto* c = new FloatGmres;
  s->content = c;
  s->ops->gettype = get_type;
  s->ops->getid = get_id;
  s->ops->setatimes = set_atimes;
  s->ops->setpreconditioner = set_preconditioner;
  s->ops->setscalingvectors = set_scaling;
  s->ops->setzeroguess = set_zero_guess;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->numiters = num_iters;
  s->ops->resnorm = res_norm;
  s->ops->lastflag = last_flag;
  s->ops->space = space;
  s->ops->free = free_solver;
  try {
    c->n = N_VGetLength(tmpl);
    c->maxl = maxl;
    c->pretype = pretype;
    c->basis.assign(static_cast<std::size_t>(maxl + 1) * static_cast<std::size_t>(c->n), 0.0f);
    c->hess.assign(static_cast<std::size_t>(maxl + 1) * maxl, 0.0);
    c->cs.assign(maxl, 0.0);
    c->sn.assign(maxl, 0.0);
    c->g.assign(maxl + 1, 0.0);
    c->y.assign(maxl, 0.0);
    c->h.assign(maxl + 1, 0.0);
  } catch (const std::bad_alloc&) {
    free_solver(s);
    fail("make_float_gmres: out of memory for a {} x {} float basis", maxl + 1, N_VGetLength(tmpl));
  }
  c->w = N_VClone(tmpl);
  c->z = N_VClone(tmpl);
  if (c->w == nullptr || c->z == nullptr) {
    free_solver(s);
    fail("make_float_gmres: could not clone the work vectors");
  }
  return s;
}

int float_gmres_set_max_restarts(SUNLinearSolver s, int max_restarts) {
  if (!is_float_gmres(s)) return SUNLS_ILL_INPUT;
  content(s).max_restarts = std::max(0, max_restarts);
  return SUNLS_SUCCESS;
}

int float_gmres_set_prec_type(SUNLinearSolver s, int pretype) {
  if (!is_float_gmres(s)) return SUNLS_ILL_INPUT;
  if (pretype != SUN_PREC_NONE && pretype != SUN_PREC_RIGHT) return SUNLS_ILL_INPUT;
  content(s).pretype = pretype;
  return SUNLS_SUCCESS;
}

bool is_float_gmres(SUNLinearSolver s) { return s != nullptr && s->ops != nullptr && s->ops->solve == solve; }

}  // namespace aerohopf::sundials
