// DynamicalSystem defaults against the analytic Brusselator: finite-difference Jacobian and
// parameter products (1e-7 relative), and the default shifted solvers (dense and sparse LU).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/shifted_lu.hpp"
#include "brusselator.hpp"

namespace aerohopf::stability {
namespace {

using testing::Brusselator;
using testing::BrusselatorConfig;

// A state away from equilibrium, so every Jacobian entry is exercised.
std::vector<double> wavy_state(const Brusselator& sys) {
  std::vector<double> w(sys.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.5 + 0.7 * std::sin(0.9 * static_cast<double>(i) + 0.3);
  return w;
}

double rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

class DefaultProducts : public ::testing::TestWithParam<int> {};

TEST_P(DefaultProducts, JacobianTimesMatchesAnalytic) {
  BrusselatorConfig c;
  c.n_interior = GetParam();
  c.analytic_products = false;  // the DynamicalSystem central difference
  const Brusselator sys(c);
  const std::vector<double> p{2.0, 5.0};
  const auto w = wavy_state(sys);
  const auto n = static_cast<Eigen::Index>(sys.size());
  Eigen::VectorXd x(n), y(n);
  for (Eigen::Index i = 0; i < n; ++i) x[i] = std::cos(1.7 * static_cast<double>(i)) + 0.2;
  sys.jacobian_times(w.data(), p, x.data(), y.data());
  const Eigen::VectorXd exact = sys.jacobian(w.data(), p) * x;
  EXPECT_LT(rel_diff(y, exact), 1e-7);
}

TEST_P(DefaultProducts, ParamDerivativeMatchesAnalytic) {
  BrusselatorConfig c;
  c.n_interior = GetParam();
  const Brusselator sys(c);
  const std::vector<double> p{2.0, 5.0};
  const auto w = wavy_state(sys);
  const auto n = static_cast<Eigen::Index>(sys.size());
  for (std::size_t k = 0; k < 2; ++k) {
    Eigen::VectorXd df(n);
    sys.param_derivative(w.data(), p, k, df.data());
    const auto exact = sys.analytic_param_derivative(w.data(), p, k);
    EXPECT_LT(rel_diff(df, Eigen::Map<const Eigen::VectorXd>(exact.data(), n)), 1e-7) << "k = " << k;
  }
  EXPECT_EQ(sys.DynamicalSystem::param_name(1), "p1");
}

INSTANTIATE_TEST_SUITE_P(OdeAndPde, DefaultProducts, ::testing::Values(0, 20));

// (A - sigma I) z = r through the default shifted_solver(), checked against the analytic A.
double shifted_residual(const Brusselator& sys, std::complex<double> sigma) {
  const std::vector<double> p{2.0, 5.0};
  const auto w = wavy_state(sys);
  auto solver = sys.shifted_solver(w.data(), p, sigma, JacobianLevel::Exact);
  EXPECT_TRUE(solver != nullptr);
  const auto n = static_cast<Eigen::Index>(sys.size());
  Eigen::VectorXd r_re(n), r_im(n), z_re(n), z_im(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    r_re[i] = std::sin(0.4 * static_cast<double>(i)) + 1.0;
    r_im[i] = std::cos(0.3 * static_cast<double>(i));
  }
  solver->solve(r_re.data(), r_im.data(), z_re.data(), z_im.data());
  const Eigen::MatrixXcd m = Eigen::MatrixXd(sys.jacobian(w.data(), p)).cast<std::complex<double>>() -
                             sigma * Eigen::MatrixXcd::Identity(n, n);
  const Eigen::VectorXcd z = z_re.cast<std::complex<double>>() + std::complex<double>(0, 1) * z_im;
  const Eigen::VectorXcd r = r_re.cast<std::complex<double>>() + std::complex<double>(0, 1) * r_im;
  return (m * z - r).norm() / r.norm();
}

TEST(DefaultShiftedSolver, SparseLuOfAssembledJacobian) {
  BrusselatorConfig c;
  c.n_interior = 30;
  EXPECT_LT(shifted_residual(Brusselator(c), {0.3, 2.1}), 1e-12);
}

TEST(DefaultShiftedSolver, DenseLuFromJacobianProducts) {
  BrusselatorConfig c;
  c.n_interior = 30;
  c.assembled = false;
  c.analytic_products = false;  // dense matrix from finite differences: accurate to ~1e-8
  EXPECT_LT(shifted_residual(Brusselator(c), {0.3, 2.1}), 1e-6);
}

TEST(DefaultShiftedSolver, ExactlySingularShiftIsAnError) {
  // At w = (0, y) the ODE Jacobian [[-(B+1), 0], [B, 0]] has a zero column: sigma = 0 is singular.
  for (bool assembled : {true, false}) {
    BrusselatorConfig c;
    c.assembled = assembled;
    const Brusselator sys(c);
    const std::vector<double> w{0.0, 1.0}, p{2.0, 5.0};
    try {
      (void)sys.shifted_solver(w.data(), p, 0.0, JacobianLevel::Exact);
      ADD_FAILURE() << "no error for a singular shift";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace aerohopf::stability
