// Flow kernels on the AGARD grids: residual time per cell, Jacobian assembly (first order and
// exact second order), block-ILU factorisation and solve, and peak memory. Results as JSON.
// Usage: bench_flow [preset ...] (default: coarse) > results.json
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/grid/generators.hpp"
#include "aerohopf/linalg/block_ilu.hpp"
#include "bench_support.hpp"

using namespace aerohopf;

namespace {

using bench::time_best;

nlohmann::json bench_preset(const std::string& preset) {
  flow::FlowOptions o;
  o.mach = 0.96;
  const flow::EulerSystem sys(grid::make_agard_wing(grid::agard_preset(preset)), o);
  std::vector<double> w(sys.size()), r(sys.size()), x(sys.size(), 1.0), y(sys.size());
  sys.set_free_stream(w.data());
  sys.residual(w.data(), r.data());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] += 1e-3 * r[i] * sys.volume(i / 5);  // non-uniform state
  nlohmann::json j;
  j["preset"] = preset;
  j["n_cells"] = sys.n_cells();
  j["n_points"] = sys.grid().point_count();
  const double t_res = time_best(5, [&] { sys.residual(w.data(), r.data()); });
  j["residual_s"] = t_res;
  j["residual_ns_per_cell"] = 1e9 * t_res / static_cast<double>(sys.n_cells());
  flow::BlockMatrix J1(flow::jacobian_pattern(sys, 1)), J2(flow::jacobian_pattern(sys, 2));
  j["jacobian1_s"] = time_best(2, [&] { flow::assemble_jacobian(sys, w.data(), 1, J1); });
  j["jacobian2_s"] = time_best(2, [&] { flow::assemble_jacobian(sys, w.data(), 2, J2); });
  j["jacobian1_over_residual"] = j["jacobian1_s"].get<double>() / t_res;
  j["jacobian2_over_residual"] = j["jacobian2_s"].get<double>() / t_res;
  std::vector<double> shift(sys.n_cells(), 1.0);
  for (int idx = 0; idx < J1.nnz_blocks(); ++idx) J1.block_at(idx) *= -1.0;
  J1.add_to_diagonal(shift);
  linalg::BlockIlu0<5> ilu;
  j["ilu_factor_s"] = time_best(3, [&] { ilu.factor(J1); });
  j["ilu_solve_s"] = time_best(5, [&] { ilu.solve(x.data(), y.data()); });
  j["matvec2_s"] = time_best(5, [&] { J2.multiply(x.data(), y.data()); });
  {
    flow::FloatBlockMatrix J2f(flow::jacobian_pattern(sys, 2));
    flow::assemble_jacobian(sys, w.data(), 2, J2f);
    j["matvec2_float_s"] = time_best(5, [&] { J2f.multiply(x.data(), y.data()); });
  }
  // The storage-free exact products (two directions at once, and one).
  std::vector<double> x2(x), y2(y.size());
  j["dual_product2_s"] = time_best(3, [&] {
    flow::jacobian_product<2>(sys, w.data(), 2, {x.data(), x2.data()}, {y.data(), y2.data()});
  });
  j["dual_product1_s"] = time_best(3, [&] { flow::jacobian_product<1>(sys, w.data(), 2, {x.data()}, {y.data()}); });
  j["dual_product2_over_residual"] = j["dual_product2_s"].get<double>() / t_res;
  j["peak_rss_mb"] = peak_rss_mb();
  j["peak_bytes_per_point"] = peak_rss_mb() * 1048576.0 / static_cast<double>(sys.grid().point_count());
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> presets;
  for (int i = 1; i < argc; ++i) presets.emplace_back(argv[i]);
  if (presets.empty()) presets.push_back("coarse");
  nlohmann::json out;
  for (const auto& p : presets) {
    out[p] = bench_preset(p);
    std::fprintf(stderr, "%s\n", out[p].dump().c_str());
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
