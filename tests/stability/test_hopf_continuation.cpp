// Hopf-branch continuation against the closed-form Hopf curves of the Brusselator: the ODE in
// (A, B) with the moving equilibrium (full form), B = 1 + A^2, omega = A, by pseudo-arclength,
// sequenced and natural steps; the same on the 1D reaction-diffusion Brusselator, also with a weak
// preconditioner mended by the equilibrium direction. The fold of a normal form, step cuts, resume
// and bad input: test_hopf_continuation_fold.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <Eigen/LU>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/eigen_start.hpp"
#include "aerohopf/stability/hopf_continuation.hpp"
#include "brusselator.hpp"
#include "hopf_continuation_test_support.hpp"

namespace aerohopf::stability {
namespace {

using testing::Brusselator;
using testing::BrusselatorConfig;
using testing::report;
using testing::tight_newton;

// The Brusselator Hopf point in B at A = a, from the eigenvector (a^2, 1 - B + i a) of i a, B off by 0.1.
HopfResult brusselator_start(const Brusselator& sys, double a) {
  const double b = 1.0 + a * a + 0.1;
  RitzPair pair;
  pair.value = {0.0, a};
  pair.vector.resize(2);
  pair.vector << std::complex<double>(a * a, 0.0), std::complex<double>(1.0 - b, a);
  HopfOptions h;
  h.k_mu = 1;
  h.form = HopfForm::Full;
  h.newton = tight_newton();
  return solve_hopf(sys, {a, b}, make_hopf_guess(pair, sys.equilibrium({a, b}), b), h);
}

ContinuationOptions brusselator_options(ContinuationMethod m) {
  ContinuationOptions o;
  o.method = m;
  o.k_mu = 1;
  o.k_lambda = 0;
  o.lambda_end = 3.0;
  o.ds0 = 0.02;
  o.ds_max = 0.4;
  o.hopf.form = HopfForm::Full;
  o.hopf.newton = tight_newton();
  return o;
}

struct Errors {
  double mu = 0.0, omega = 0.0, w = 0.0;
};

Errors brusselator_errors(const Brusselator& sys, const HopfBranch& br) {
  Errors e;
  for (const auto& pt : br.points) {
    e.mu = std::max(e.mu, std::abs(pt.mu - (1.0 + pt.lambda * pt.lambda)));
    e.omega = std::max(e.omega, std::abs(pt.omega - pt.lambda));
    const auto w = sys.equilibrium({pt.lambda, pt.mu});
    for (std::size_t i = 0; i < w.size(); ++i) e.w = std::max(e.w, std::abs(pt.w[i] - w[i]));
  }
  return e;
}

class BrusselatorBranch : public ::testing::TestWithParam<ContinuationMethod> {};

TEST_P(BrusselatorBranch, FollowsTheClosedFormCurveFromAEquals1To3) {
  const Brusselator sys(BrusselatorConfig{});
  const HopfResult start = brusselator_start(sys, 1.0);
  ASSERT_TRUE(start.converged) << start.message;
  const HopfBranch br = trace_hopf_branch(sys, {1.0, start.mu}, start, brusselator_options(GetParam()));
  const Errors e = brusselator_errors(sys, br);
  const ContinuationMethod m = GetParam();
  report(m == ContinuationMethod::Natural     ? "Brusselator, natural"
         : m == ContinuationMethod::Sequenced ? "Brusselator, sequenced pseudo-arclength"
                                              : "Brusselator, pseudo-arclength",
         br, e.mu, e.omega);
  ASSERT_TRUE(br.completed) << br.message;
  EXPECT_EQ(br.stop, BranchStop::completed);
  EXPECT_GE(br.points.size(), 10u);
  EXPECT_EQ(br.points.back().lambda, 3.0);
  EXPECT_LT(e.mu, 1e-8);
  EXPECT_LT(e.omega, 1e-8);
  EXPECT_LT(e.w, 1e-8);
  EXPECT_EQ(br.folds, 0);
  double ds_hi = 0.0;
  for (std::size_t i = 1; i < br.points.size(); ++i) {
    EXPECT_GT(br.points[i].lambda, br.points[i - 1].lambda) << i;
    ds_hi = std::max(ds_hi, br.points[i].ds);
  }
  EXPECT_GT(ds_hi, 4.0 * 0.02);  // the step grew from ds0: adaptive
}

INSTANTIATE_TEST_SUITE_P(Methods, BrusselatorBranch,
                         ::testing::Values(ContinuationMethod::PseudoArclength, ContinuationMethod::Sequenced,
                                           ContinuationMethod::Natural));

// The sequenced corrector converges as Newton does: its parameter columns are the total
// derivatives along the equilibrium (which moves with both A and B here), so from the same
// predictor it needs no more steps than the fully coupled corrector, and lands on the same curve.
TEST(BrusselatorBranchSequenced, NeedsNoMoreNewtonStepsThanTheCoupledCorrector) {
  const Brusselator sys(BrusselatorConfig{});
  const HopfResult start = brusselator_start(sys, 1.0);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = brusselator_options(ContinuationMethod::Sequenced);
  o.target_newton_steps = 1000;  // no step adaptation: the same points by both correctors
  o.ds_max = o.ds0;
  o.lambda_end = 1.4;
  const HopfBranch seq = trace_hopf_branch(sys, {1.0, start.mu}, start, o);
  o.method = ContinuationMethod::PseudoArclength;
  const HopfBranch cpl = trace_hopf_branch(sys, {1.0, start.mu}, start, o);
  ASSERT_TRUE(seq.completed) << seq.message;
  ASSERT_TRUE(cpl.completed) << cpl.message;
  ASSERT_EQ(seq.points.size(), cpl.points.size());
  long n_seq = 0, n_cpl = 0;
  for (std::size_t i = 1; i < seq.points.size(); ++i) {
    EXPECT_NEAR(seq.points[i].lambda, cpl.points[i].lambda, 1e-9) << i;
    EXPECT_NEAR(seq.points[i].mu, cpl.points[i].mu, 1e-9) << i;
    n_seq += seq.points[i].newton_steps;
    n_cpl += cpl.points[i].newton_steps;
  }
  std::cout << "[sequenced vs coupled] " << seq.points.size() << " points, Newton steps " << n_seq << " vs " << n_cpl
            << "\n";
  EXPECT_LE(n_seq, n_cpl);
}

// The 1D reaction-diffusion Brusselator (20 interior points, 40 states): the Hopf point of mode 1
// in B, B* = 1 + A^2 - (d1 + d2) l_1, traced in A with the moving equilibrium, Krylov on 84 unknowns.
// The largest relative errors of the branch's mu and omega against the PDE's closed-form curve.
Errors brusselator_pde_errors(const Brusselator& sys, const HopfBranch& br) {
  Errors e;
  for (const auto& pt : br.points) {
    const auto [b, om] = sys.hopf_in_b(pt.lambda);
    e.mu = std::max(e.mu, std::abs(pt.mu - b) / b);
    e.omega = std::max(e.omega, std::abs(pt.omega - om) / om);
  }
  return e;
}

// The PDE's Hopf point in B at A = a0 (the full form), from its critical pair at B* - 0.1.
HopfResult brusselator_pde_start(const Brusselator& sys, double a0) {
  const auto [b_star, om_star] = sys.hopf_in_b(a0);
  const std::vector<double> p{a0, b_star - 0.1};
  const std::vector<double> w0 = sys.equilibrium(p);
  const auto cp = find_critical_pair(sys, w0.data(), p, {om_star});
  if (!cp.found) throw Error("the critical pair: " + cp.message);
  HopfOptions h;
  h.k_mu = 1;
  h.form = HopfForm::Full;
  h.newton = tight_newton();
  return solve_hopf(sys, p, make_hopf_guess(cp.critical, w0, p[1]), h);
}

TEST(BrusselatorPdeBranch, FollowsTheClosedFormCurveInA) {
  BrusselatorConfig c;
  c.n_interior = 20;
  const Brusselator sys(c);
  const double a0 = 2.0;
  const HopfResult start = brusselator_pde_start(sys, a0);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = brusselator_options(ContinuationMethod::PseudoArclength);
  o.lambda_end = 2.6;
  const HopfBranch br = trace_hopf_branch(sys, {a0, start.mu}, start, o);
  const Errors e = brusselator_pde_errors(sys, br);
  const double e_mu = e.mu, e_om = e.omega;
  report("Brusselator PDE, pseudo-arclength", br, e_mu, e_om);
  ASSERT_TRUE(br.completed) << br.message;
  EXPECT_GE(br.points.size(), 5u);
  EXPECT_EQ(br.points.back().lambda, 2.6);
  EXPECT_LT(e_mu, 1e-8);
  EXPECT_LT(e_om, 1e-8);
}

// A deliberately weak preconditioner for the 1D Brusselator: the 2 x 2 block Jacobi of A - sigma I
// (the diffusion between points left out). Like the flow's block ILU on a change of free stream,
// it is far off on the parameter columns: their residual sits at the boundary (x = A, y = B/A
// there) and in the reaction terms, while their response is the change of the whole equilibrium.
class BlockJacobi final : public ShiftedSolver {
 public:
  BlockJacobi(const Eigen::SparseMatrix<double>& a, std::complex<double> sigma) {
    for (Eigen::Index i = 0; 2 * i < a.rows(); ++i) {
      Eigen::Matrix2cd b;
      b << a.coeff(2 * i, 2 * i) - sigma, a.coeff(2 * i, 2 * i + 1), a.coeff(2 * i + 1, 2 * i),
          a.coeff(2 * i + 1, 2 * i + 1) - sigma;
      inv_.push_back(b.inverse());
    }
  }
  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) override {
    for (std::size_t i = 0; i < inv_.size(); ++i) {
      Eigen::Vector2cd r;
      for (std::size_t c = 0; c < 2; ++c)
        r[static_cast<Eigen::Index>(c)] = {r_re[2 * i + c], r_im ? r_im[2 * i + c] : 0.0};
      const Eigen::Vector2cd z = inv_[i] * r;
      for (std::size_t c = 0; c < 2; ++c) {
        z_re[2 * i + c] = z[static_cast<Eigen::Index>(c)].real();
        z_im[2 * i + c] = z[static_cast<Eigen::Index>(c)].imag();
      }
    }
  }

 private:
  std::vector<Eigen::Matrix2cd> inv_;
};

class JacobiBrusselator : public Brusselator {
 public:
  using Brusselator::Brusselator;
  std::unique_ptr<ShiftedSolver> shifted_solver(const double* w, const std::vector<double>& p,
                                                std::complex<double> sigma, JacobianLevel) const override {
    return std::make_unique<BlockJacobi>(jacobian(w, p), sigma);
  }
};

// HopfOptions::equilibrium_direction: with the equilibrium's exact dw/dA and dw/dB (x = A, y = B/A
// at every point) the weak preconditioner's parameter columns become exact in the equilibrium
// rows. The same curve (the closed form to 1e-8) either way, from the same start with the same
// steps (GMRES(30)); the linear iterations show the columns' repair.
TEST(BrusselatorPdeBranch, TheEquilibriumDirectionMendsAWeakPreconditionersParameterColumns) {
  BrusselatorConfig c;
  c.n_interior = 20;
  const Brusselator exact(c);
  const JacobiBrusselator sys(c);
  const double a0 = 2.0;
  const HopfResult start = brusselator_pde_start(exact, a0);  // by the exact LU
  ASSERT_TRUE(start.converged) << start.message;
  long iterations[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    ContinuationOptions o = brusselator_options(ContinuationMethod::PseudoArclength);
    o.lambda_end = 2.4;
    o.ds0 = o.ds_max = 0.05;
    o.target_newton_steps = 1000;  // no step adaptation: the same steps both ways
    if (with == 1) {
      o.hopf.equilibrium_direction = [](const std::vector<double>&, const std::vector<double>& pp, std::size_t k,
                                        std::vector<double>& dw) {
        for (std::size_t i = 0; 2 * i < dw.size(); ++i) {
          dw[2 * i] = k == 0 ? 1.0 : 0.0;
          dw[2 * i + 1] = k == 0 ? -pp[1] / (pp[0] * pp[0]) : 1.0 / pp[0];
        }
        return true;
      };
    }
    const HopfBranch br = trace_hopf_branch(sys, {a0, start.mu}, start, o);
    const Errors e = brusselator_pde_errors(exact, br);
    const double e_mu = e.mu, e_om = e.omega;
    for (const auto& pt : br.points) iterations[with] += pt.linear_iterations;
    report(with ? "Brusselator PDE, block Jacobi, with dw/dp" : "Brusselator PDE, block Jacobi", br, e_mu, e_om);
    std::cout << "  linear iterations " << iterations[with] << "\n";
    ASSERT_TRUE(br.completed) << br.message;
    EXPECT_EQ(br.points.back().lambda, 2.4);
    EXPECT_LT(e_mu, 1e-8);
    EXPECT_LT(e_om, 1e-8);
  }
  // Measured: 1004 GMRES iterations (21 Newton steps) without, 851 (20) with.
  EXPECT_LT(static_cast<double>(iterations[1]), 0.9 * static_cast<double>(iterations[0]));
}

}  // namespace
}  // namespace aerohopf::stability
