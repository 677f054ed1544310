// The direct Hopf solve on the CFD pitch-plunge aerofoil (NACA 64A010 slab, Isogai case A,
// M 0.7) at the case's fixed mass ratio 60, in the free-stream speed: the sweep brackets the
// crossing of the plunge-dominated mode, KINSOL converges the reduced Hopf system, the critical
// eigenvalue's real part changes sign across the Hopf speed and its imaginary part is omega*.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/coupling/aeroelastic_dynamics.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/grid/generators.hpp"
#include "aerohopf/stability/hopf_bracket.hpp"
#include "coupling/reduced_form_equilibrium.hpp"

using namespace aerohopf;

TEST(PitchPlungeHopf, SpeedIndexAtMassRatio60) {
  grid::AerofoilSlabParams gp;
  gp.section = "naca64a010";
  gp.o.n_around = 33;
  gp.o.n_normal = 17;
  flow::FlowOptions fo;
  fo.mach = 0.7;
  const double u_ref = 8.0;  // U* the structural model is built for; the speed ratio scales it
  const structure::PitchPlungeParams pp = structure::isogai_case_a(u_ref);
  const coupling::AeroelasticSystem sys =
      coupling::make_pitch_plunge_system(grid::make_aerofoil_slab(gp), fo, pp, gp.span_width);
  std::vector<double> wf;
  ASSERT_TRUE(aerohopf::testing::steady_for_reduced_form(sys, wf).converged);
  const std::vector<double> w0 = sys.rest_state(&wf);
  const coupling::AeroelasticDynamics dyn(sys);
  const double mu = structure::pitch_plunge_mu(pp);  // mass ratio 60

  std::vector<double> ratios;
  for (int i = 0; i <= 8; ++i) ratios.push_back(1.0 + 0.125 * i);
  stability::EigenOptions eig;
  eig.n_wanted = 4;
  const double w1 = sys.model().natural_frequencies()[0];
  const auto br = stability::bracket_hopf(dyn, w0, {mu, 1.0}, 1, ratios, {w1, 1.5 * w1}, eig,
                                          [](const stability::SweepPoint& s) {
                                            std::printf("[ sweep  ] U/U_ref %.3f  lambda %.5e %+.5ei\n", s.mu,
                                                        s.critical.real(), s.critical.imag());
                                          });
  ASSERT_TRUE(br.found) << br.message;

  stability::HopfOptions ho;
  ho.k_mu = 1;
  ho.preconditioner_level = stability::JacobianLevel::Exact;  // a small system: UMFPACK
  const stability::HopfResult h = stability::solve_hopf(dyn, {mu, 1.0}, br.guess, ho);
  ASSERT_TRUE(h.converged) << h.message;
  const double u_star = u_ref * h.mu;
  std::printf("[ hopf   ] U* %.6f  V* %.6f  omega* %.8f (c/U)  omega/omega_alpha %.5f  Newton %ld\n", u_star,
              u_star / std::sqrt(pp.mass_ratio), h.omega, h.omega * u_star / 2.0, h.newton_steps);
  EXPECT_LE(h.newton_steps, 8);

  const auto critical = [&](double r) {
    const auto cp = stability::find_critical_pair(dyn, w0.data(), {mu, r}, {h.omega}, eig);
    EXPECT_TRUE(cp.found) << cp.message;
    return cp.critical.value;
  };
  const std::complex<double> below = critical(0.98 * h.mu), above = critical(1.02 * h.mu), at = critical(h.mu);
  EXPECT_NE(below.real() < 0.0, above.real() < 0.0);
  EXPECT_LT(std::abs(at.real()), 1e-8 * h.omega);
  EXPECT_NEAR(at.imag(), h.omega, 1e-8 * h.omega);
}
