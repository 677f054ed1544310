// Natural-parameter steps of the Hopf-branch continuation (the paper's method): lambda +=
// dlambda, and solve_hopf from the previous points extrapolated to the new lambda, with the
// equilibrium there solved first when the caller supplies it (ContinuationOptions::natural_equilibrium).
#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"
#include "hopf_continuation_detail.hpp"

namespace aerohopf::stability {

// Within round-off of lambda_end counts as reaching it: equal steps that should end there (0.8285
// + 15 x 0.0001 = 0.83) fall short by an ulp or two, which would leave a last step of 1e-16.
double natural_lambda(const ContinuationOptions& o, double lambda, double dlambda) {
  const double to_end = o.lambda_end - lambda;
  return to_end * dlambda > 0.0 && std::abs(to_end) <= std::abs(dlambda) * (1.0 + 1e-9) ? o.lambda_end
                                                                                        : lambda + dlambda;
}

bool is_jump(double x, double last, double predicted, double max_jump) {
  return std::abs(x - last) > max_jump * std::abs(last) && std::abs(x - predicted) > max_jump * std::abs(predicted);
}

namespace detail {

// The secant through the last two points; at the first step the tangent, so that the guess is no
// Hopf point of A(w, p) itself (A - i omega I would be singular there when A does not depend on
// lambda), or the last point itself when the equilibrium is re-solved (A then moves with lambda).
Point Tracer::natural_guess(const std::vector<double>& q, double lambda) {
  const auto& pts = br_.points;
  const Point& last = pts.back();
  try {
    if (pts.size() >= 2) {
      const Point& prev = pts[pts.size() - 2];
      return lerp(prev, last, (lambda - prev.lambda) / (last.lambda - prev.lambda), q);
    }
    if (!o_.natural_equilibrium) return tangent_predictor(q, lambda - last.lambda);
  } catch (const Error&) {  // keep the last point as the guess
  }
  Point g = last;
  normalise(q, g);
  return g;
}

double Tracer::natural_next(double lambda, double ds) const {
  if (lambda == o_.lambda_end) return 0.0;
  return natural_lambda(o_, lambda, dir_ * next_ds(o_, ds, br_.points.back().newton_steps) * s_[0]);
}

std::string Tracer::natural_jump(const Point& pt, const Point& g) const {
  const Point& last = br_.points.back();
  if (!(o_.max_jump > 0.0) ||
      (!is_jump(pt.mu, last.mu, g.mu, o_.max_jump) && !is_jump(pt.omega, last.omega, g.omega, o_.max_jump)))
    return "";
  return fmt::format(
      "the point jumped ({} {:.6g} -> {:.6g}, predicted {:.6g}; omega {:.6g} -> {:.6g}, predicted {:.6g}; max_jump = "
      "{}): another branch, or a fold in {}",
      sys_.param_name(o_.k_mu), last.mu, pt.mu, g.mu, last.omega, pt.omega, g.omega, o_.max_jump,
      sys_.param_name(o_.k_lambda));
}

Outcome Tracer::natural_step(double ds) {
  const Point& last = br_.points.back();
  const std::vector<double> q = fresh_q(last);
  const double lambda = natural_lambda(o_, last.lambda, dir_ * ds * s_[0]);
  try {
    Point g = natural_guess(q, lambda);
    std::vector<double> p = p_;
    p[o_.k_lambda] = lambda;
    p[o_.k_mu] = g.mu;
    HopfOptions h = o_.hopf;
    h.k_mu = o_.k_mu;
    if (o_.natural_equilibrium) {
      std::string why;
      if (!o_.natural_equilibrium(NaturalStep{lambda, p, natural_next(lambda, ds)}, br_.points, g.w, why))
        return Outcome{false, {}, why};
      h.equilibrium_tol = std::max(h.equilibrium_tol, 2.0 * equilibrium_residual(sys_, g.w, p, o_.k_mu, g.mu));
    }
    const HopfResult r = solve_hopf(sys_, p, HopfGuess{g.w, g.P1, g.P2, q, g.mu, g.omega}, h);
    Outcome out{r.converged, {}, r.message};
    out.pt.lambda = lambda;
    out.pt.mu = r.mu;
    out.pt.omega = r.omega;
    out.pt.w = r.w;
    out.pt.P1 = r.P1;
    out.pt.P2 = r.P2;
    out.pt.newton_steps = r.newton_steps;
    for (long n : r.linear_iterations) out.pt.linear_iterations += n;
    if (out.ok) {
      out.why = natural_jump(out.pt, g);
      out.ok = out.why.empty();
    }
    return out;
  } catch (const Error& e) {
    return Outcome{false, {}, e.what()};
  }
}

}  // namespace detail

}  // namespace aerohopf::stability
