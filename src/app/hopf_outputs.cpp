// What the hopf, trace and verify commands write of a flutter point beyond the numbers: the
// eigen start's sweep table and plot, and the flutter mode for ParaView (hopf_case.hpp).
#include <spdlog/spdlog.h>

#include <cmath>
#include <complex>
#include <sstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/grid/vtk.hpp"
#include "hopf_case.hpp"
#include "plot.hpp"

namespace aerohopf::app {

/// The flutter mode for ParaView: Re and Im of the flow part of P as cell fields (conserved
/// variables, per unit structural amplitude), and one period of the motion as a time series
/// (mode_anim.pvd) of the grid deformed by Re(P_s e^{i phase}), scaled so that the largest surface
/// displacement is 5 % of the reference length, with the flow perturbation in phase.
void write_flutter_mode(const std::string& out, const coupling::AeroelasticSystem& sys,
                        const stability::HopfResult& h) {
  const auto& g = sys.flow().grid();
  const auto& num = sys.flow().numbering();
  const int n = sys.n_modes();
  const std::size_t nf = sys.n_flow();
  const auto field = [&](const std::vector<double>& P, const char* name) {
    grid::VtkArray a{name, flow::kNumVars, {}};
    for (std::size_t b = 0; b < g.blocks.size(); ++b) {
      const std::size_t off = flow::kNumVars * num.offset[b];
      a.values.emplace_back(P.begin() + static_cast<std::ptrdiff_t>(off),
                            P.begin() + static_cast<std::ptrdiff_t>(off + flow::kNumVars * g.blocks[b].cell_count()));
    }
    return a;
  };
  grid::write_vtk(out, "mode", g, {field(h.P1, "P_re"), field(h.P2, "P_im")});
  // Scale: the largest surface displacement of Re/Im combinations about 5 % of L.
  double surf = 0.0;
  for (int m = 0; m < n; ++m)
    surf += std::abs(std::complex<double>(h.P1[nf + m], h.P2[nf + m])) * sys.motion().max_surface_displacement(m);
  const double scale = surf > 0.0 ? 0.05 / surf : 0.0;
  constexpr int kFrames = 12;
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (int f = 0; f < kFrames; ++f) {
    const double phase = 2.0 * 3.14159265358979323846 * f / kFrames;
    const double c = std::cos(phase), s_ = std::sin(phase);
    std::vector<double> q(static_cast<std::size_t>(n));
    for (int m = 0; m < n; ++m) q[m] = scale * (c * h.P1[nf + m] - s_ * h.P2[nf + m]);
    coupling::BlockPoints x;
    sys.motion().positions(q.data(), x);
    grid::MultiBlockGrid moved = g;
    for (std::size_t b = 0; b < moved.blocks.size(); ++b) moved.blocks[b].points() = x[b];
    std::vector<double> dw(nf);
    for (std::size_t i = 0; i < nf; ++i) dw[i] = scale * (c * h.P1[i] - s_ * h.P2[i]);
    const std::string base = fmt::format("mode_anim_{:02d}", f);
    grid::write_vtk(out, base, moved, {field(dw, "dw")});
    pvd << fmt::format("<DataSet timestep=\"{}\" file=\"{}.vtm\"/>\n", f, base);
  }
  pvd << "</Collection>\n</VTKFile>\n";
  write_text_atomically(out + "/mode_anim.pvd", pvd.str());
}

namespace {

/// sweep.png: Re lambda and Im lambda of every p-k branch against the swept parameter.
void plot_sweep(const std::string& out, const std::string& xlabel, bool log_x, int branches) {
  std::string re, im;
  for (int b = 0; b < branches; ++b) {
    re += fmt::format("{}'sweep.csv' using 1:{} with linespoints title 'branch {}'", b ? ", " : "", 4 + 2 * b, b + 1);
    im += fmt::format("{}'sweep.csv' using 1:{} with linespoints title 'branch {}'", b ? ", " : "", 5 + 2 * b, b + 1);
  }
  run_gnuplot(out, "sweep",
              fmt::format("set datafile separator ','\nset key autotitle columnhead\n{3}set multiplot layout 2,1\n"
                          "set grid\nset xlabel '{0}'\nset ylabel 'Re lambda (damping)'\nplot {1}, 0 with lines lt -1 "
                          "notitle\nset ylabel 'Im lambda (frequency, U/L)'\nplot {2}\nunset multiplot\n",
                          xlabel, re, im, log_x ? "set logscale x\n" : ""));
}

}  // namespace

stability::HopfGuess bracket(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                             const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                             const std::vector<double>& values, const std::string& out, nlohmann::json& info,
                             coupling::TransferStore store) {
  const SweepStart s = sweep_for_hopf(hc, dyn, w0, p, k, values, std::move(store));
  write_text_atomically(out + "/sweep.csv", s.csv);
  if (hc.pk_start) plot_sweep(out, hc.sweep_speed ? "U / U_ref" : "mu", !hc.sweep_speed, s.branches);
  if (!s.found) fail("no Hopf point bracketed: {}", s.message);
  info = s.info;
  return s.guess;
}

const std::vector<std::string>& hopf_results() {
  static const std::vector<std::string> files{"hopf.json", "sweep.csv", "sweep.gp", "sweep.png",     "history.csv",
                                              "mode.csv",  "mode.vtm",  "mode",     "mode_anim.pvd", "mode_anim_*"};
  return files;
}

}  // namespace aerohopf::app
