#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include "aerohopf/coupling/aeroelastic_dynamics.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/stability/eigen_start.hpp"
#include "aerohopf/core/resources.hpp"
#include "aeroelastic_fixture.hpp"
using namespace aerohopf;
TEST(Dbg, AgardTiny) {
  auto c = aerohopf::testing::agard_coupled("tiny", 0.96);
  const auto& sys = *c.system;
  flow::EulerSystem flow = sys.flow();
  std::vector<double> wf(flow.size()); flow.set_free_stream(wf.data());
  ASSERT_TRUE(flow::solve_steady(flow, wf, flow::SteadyOptions{}, {}).converged);
  const std::vector<double> w0 = sys.rest_state(&wf);
  coupling::ShiftedSolveOptions so; so.direct_limit = 0;
  const coupling::AeroelasticDynamics dyn(sys, so);
  const Eigen::VectorXd wn = sys.model().natural_frequencies();
  const double L = c.params.root_chord_m;
  const double mu_exp = structure::density_ratio(0.0634, L, c.modal.m_ref);
  std::printf("wn %g %g  mu_exp %g m_ref %g\n", wn[0], wn[1], mu_exp, c.modal.m_ref);
  stability::EigenOptions eig; eig.n_wanted = 3; eig.krylov_dim = 20;
  for (double f : {0.25, 0.5, 1.0, 2.0}) {
    Stopwatch t;
    const double mu = f * mu_exp;
    const auto cp = stability::find_critical_pair(dyn, w0.data(), {mu}, {wn[0], wn[1]}, eig);
    std::printf("mu %g (%.2f mu_exp) %.1fs:", mu, f, t.seconds());
    for (const auto& p : cp.spectrum) std::printf(" (%.5f%+.4fi s%.2f)", p.value.real(), p.value.imag(), p.vector.tail(8).norm());
    std::printf("\n");
    std::fflush(stdout);
  }
}
