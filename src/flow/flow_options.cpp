#include "aerohopf/flow/flow_options.hpp"

#include <cmath>

#include "aerohopf/core/error.hpp"

namespace aerohopf::flow {

FlowOptions read_flow_options(const Section& s) {
  FlowOptions o;
  o.mach = s.get_double("mach", o.mach, 1e-3, 20.0);
  o.alpha_deg = s.get_double("alpha_deg", o.alpha_deg, -30.0, 30.0);
  const std::string flux = s.get_choice("flux", "osher", flux_names());
  o.flux = parse_flux(flux);
  o.order = s.get_int("order", o.order, 1, 2);
  o.kappa = s.get_double("kappa", o.kappa, -1.0, 1.0);
  o.limiter_eps = s.get_double("limiter_eps", o.limiter_eps, 0.0, 1.0);
  o.entropy_fix = s.get_double("entropy_fix", o.entropy_fix, 0.0, 1.0);
  // sqrt(lam^2 + d^2) with d = 0 is |lam| again, with no derivative at lam = 0.
  if (o.flux == FluxType::RoeSmooth && !(o.entropy_fix > 0.0))
    fail("{}: flux = \"roe-smooth\" needs entropy_fix > 0 (the smoothing width, a fraction of c)",
         s.where("entropy_fix"));
  o.x_moment = s.get_double("x_moment", o.x_moment);
  o.z_moment = s.get_double("z_moment", o.z_moment);
  o.reference_area = s.get_double("reference_area", o.reference_area, 0.0, 1e12);
  o.reference_chord = s.get_double("reference_chord", o.reference_chord, 1e-12, 1e12);
  s.finish();
  return o;
}

Cons<double> free_stream(const FlowOptions& o) {
  const double a = o.alpha_deg * 3.14159265358979323846 / 180.0;
  const double p = 1.0 / (kGamma * o.mach * o.mach);
  const double u = std::cos(a), w = std::sin(a);
  return {1.0, u, 0.0, w, p / (kGamma - 1.0) + 0.5};
}

}  // namespace aerohopf::flow
