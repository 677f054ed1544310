#pragma once
// Jacobians A = dR/dw of the semi-discrete Euler residual as 5x5 block-sparse matrices. Face
// fluxes and ghost kernels are differentiated exactly by forward-mode dual numbers and chained
// through the ghost rules (boundary conditions, connections), so order 1 is the analytic
// Jacobian of the first-order scheme and order 2 the exact Jacobian of the full second-order
// residual, limiter included.
#include <array>
#include <vector>

#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/linalg/block_sparse.hpp"

namespace aerohopf::flow {

using BlockMatrix = linalg::BlockSparseMatrix<kNumVars>;
/// Single-precision blocks: the storage of Jacobians that only feed a preconditioner.
using FloatBlockMatrix = linalg::BlockSparseMatrix<kNumVars, float>;

/// Block pattern (columns of every block row) of dR/dw for a stencil of `order` (1 or 2).
std::vector<std::vector<int>> jacobian_pattern(const EulerSystem& sys, int order);

/// A = dR/dw at w of the residual discretised to `order` (regardless of sys.options().order).
/// J must have a pattern from jacobian_pattern(sys, order') with order' >= order. With float
/// blocks every contribution is rounded as it is added (for preconditioners).
template <class T>
void assemble_jacobian(const EulerSystem& sys, const double* w, int order, linalg::BlockSparseMatrix<kNumVars, T>& J);

/// y_k = A x_k for K = 1 or 2 directions at once, A = dR/dw at w of the residual discretised to
/// `order`: exact, by forward-mode dual numbers with K directions through the ghost rules and the
/// face fluxes, with no stored matrix (one pass over the faces; about 3 residual evaluations for
/// K = 2 on the AGARD grids). The y_k must not alias w or the x_k.
template <int K>
void jacobian_product(const EulerSystem& sys, const double* w, int order, const std::array<const double*, K>& x,
                      const std::array<double*, K>& y);

/// Matrix-free product A x ~ (R(w + h x) - R(w - h x)) / (2h) (METHOD.md Eq. 22) with
/// h = 1e-7 (1 + rms(w)) / rms(x). The central difference errs by O(h^2 R''') truncation plus
/// O(eps |R| / h) round-off. The textbook balance h ~ eps^(1/3) ~ 6e-6 assumes R varies on the
/// scale of w, but van Albada's limiter varies on the scale sqrt(limiter_eps) ~ 1e-3 of the
/// differences between cells, so the truncation term dominates there; h = 1e-7 keeps both
/// terms near 1e-9 relative (measured against the exact Jacobian in test_flow_jacobian).
/// `scratch` holds two work vectors; ax must not alias w or x.
void matrix_free_product(const EulerSystem& sys, const double* w, const double* x, double* ax,
                         std::vector<double>& scratch);

}  // namespace aerohopf::flow
