#include "aerohopf/flow/flow_options.hpp"

#include <cmath>

#include "aerohopf/core/error.hpp"

namespace aerohopf::flow {

const TableSchema& flow_schema() {
  const FlowOptions d;
  static const TableSchema t{
      "flow",
      "The free stream and the spatial scheme.",
      {
          number("mach", d.mach, "free-stream Mach number").range(1e-3, 20.0),
          number("alpha_deg", d.alpha_deg, "incidence: the free stream is (cos a, 0, sin a), z up")
              .range(-30.0, 30.0)
              .in("deg"),
          choice("flux", "osher", flux_names(),
                 "convective flux: Osher-Chakravarthy; Roe with Harten's entropy fix; Roe with every wave speed's "
                 "modulus smoothed to sqrt(lam^2 + d^2), d = `entropy_fix` c, so that the residual and the Hopf "
                 "curve are smooth"),
          integer("order", d.order, "1: piecewise constant; 2: MUSCL reconstruction with van Albada's limiter")
              .range(1, 2),
          number("kappa", d.kappa, "MUSCL kappa (1/3: third-order upwind-biased where the flow is smooth)")
              .range(-1.0, 1.0),
          number("limiter_eps", d.limiter_eps, "van Albada's epsilon").range(0.0, 1.0),
          number("entropy_fix", d.entropy_fix,
                 "`roe`: Harten's delta as a fraction of |u| + c; `roe-smooth`: d as a fraction of c (must be > 0)")
              .range(0.0, 1.0),
          number("x_moment", d.x_moment, "moment reference point, x").in("grid units"),
          number("z_moment", d.z_moment, "moment reference point, z").in("grid units"),
          number("reference_area", d.reference_area,
                 "reference area of the force coefficients; 0: half the wall area projected on the x-y plane")
              .range(0.0, 1e12)
              .in("grid units^2"),
          number("reference_chord", d.reference_chord, "reference chord of the moment coefficient")
              .range(1e-12, 1e12)
              .in("grid units"),
      }};
  return t;
}

FlowOptions read_flow_options(const Section& s) {
  FlowOptions o;
  o.mach = s.number("mach");
  o.alpha_deg = s.number("alpha_deg");
  o.flux = parse_flux(s.choice("flux"));
  o.order = s.integer("order");
  o.kappa = s.number("kappa");
  o.limiter_eps = s.number("limiter_eps");
  o.entropy_fix = s.number("entropy_fix");
  // sqrt(lam^2 + d^2) with d = 0 is |lam| again, with no derivative at lam = 0.
  if (o.flux == FluxType::RoeSmooth && !(o.entropy_fix > 0.0))
    fail("{}: flux = \"roe-smooth\" needs entropy_fix > 0 (the smoothing width, a fraction of c)",
         s.where("entropy_fix"));
  o.x_moment = s.number("x_moment");
  o.z_moment = s.number("z_moment");
  o.reference_area = s.number("reference_area");
  o.reference_chord = s.number("reference_chord");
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
