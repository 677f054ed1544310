// Hopf-branch continuation: the continuation loop (predictors, step control, folds, landing on
// lambda_end) over the correctors of hopf_continuation_detail.hpp.
#include "aerohopf/stability/hopf_continuation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "aerohopf/core/constants.hpp"
#include "aerohopf/core/error.hpp"
#include "hopf_continuation_detail.hpp"

namespace aerohopf::stability {

namespace {

using namespace detail;

Coords automatic_scales(const Point& pt, const ContinuationOptions& o) {
  const Coords c = coords(pt);
  const double m = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2])});
  Coords s{};
  for (std::size_t i = 0; i < 3; ++i) {
    s[i] = o.scale[i] > 0.0 ? o.scale[i] : std::max(std::abs(c[i]), m > 0.0 ? 0.1 * m : 1.0);
  }
  return s;
}

}  // namespace

namespace detail {

Tracer::Tracer(const DynamicalSystem& sys, std::vector<double> p, const ContinuationOptions& o,
               const BranchCallback& cb, std::vector<Point> previous)
    : sys_(sys), p_(std::move(p)), o_(o), cb_(cb), s_(automatic_scales(previous.front(), o)) {
  if (o_.method == ContinuationMethod::Sequenced) o_.hopf.form = HopfForm::Reduced;  // about each equilibrium
  turn_limit_ = o_.max_turn_deg;
  br_.points = std::move(previous);
  const auto& pts = br_.points;
  const double l0 = pts.front().lambda;
  dir_ = o.direction != 0 ? o.direction : sign(o.lambda_end - l0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (const int d = sign(pts[i].lambda - pts[i - 1].lambda); d != 0) dir_ = d;
  }
}

Outcome Tracer::corrector(const Point& pred, const std::vector<double>& q, Roles r, const Coords& weight) {
  if (o_.method == ContinuationMethod::Sequenced) return correct_sequenced(sys_, p_, o_, pred, q, r, weight);
  Extended ex(sys_, p_, pred, q, o_, r);
  const std::vector<double> x = ex.pack(pred, q);
  ex.set_constraint(weight, x);
  return correct(sys_, p_, o_, ex, x);
}

Outcome Tracer::attempt(double ds) {
  if (o_.method == ContinuationMethod::Natural) return natural_step(ds);
  return br_.points.size() == 1 ? first_arclength_step(ds) : arclength_step(ds);
}

// The branch at lambda_last + dl to first order: u moves by -M^{-1} dR_A/dlambda dl (bordered
// preconditioner at the last point).
Point Tracer::tangent_predictor(const std::vector<double>& q, double dl) {
  const Point& last = br_.points.back();
  Extended ex(sys_, p_, last, q, o_, roles(false));
  std::vector<double> x = ex.pack(last, q);
  ex.set_constraint({1.0 / s_[0], 0.0, 0.0}, x);
  ex.setup(x.data());
  const std::vector<double>& zc = ex.border_solution();
  for (std::size_t i = 0; i + 1 < x.size(); ++i) x[i] -= zc[i] * dl;
  x.back() += dl;
  return ex.unpack(x);
}

// The last point itself at lambda + dl.
Point Tracer::last_point_at(const std::vector<double>& q, double dl) const {
  Point still = br_.points.back();
  normalise(q, still);
  still.lambda += dl;
  return still;
}

// pred with its equilibrium re-solved at its (lambda, mu) by ContinuationOptions::predict_equilibrium;
// pred itself if there is no hook or it fails. Kept whatever its residual: the re-solved
// equilibrium moves the residual into the eigenvector rows, which Newton clears in a few steps as
// in the natural trace, while a residual left in the flow rows it does not clear at all (AGARD
// coarse at 1 deg, M 0.60 -> 0.62: 2.9 against 0.29, but the latter a uniform offset of the
// free stream, flow::shift_state).
Point Tracer::settle(const Point& pred, const std::vector<std::pair<double, double>>& blend) {
  if (!settles()) return pred;
  Point moved = pred;
  std::vector<double> p = p_;
  p[o_.k_lambda] = pred.lambda;
  p[o_.k_mu] = pred.mu;
  std::string why;
  try {
    if (o_.predict_equilibrium(moved.w, blend, p, why)) return moved;
  } catch (const Error&) {
  }
  return pred;
}

// From a single point: the tangent predictor and the natural constraint lambda = lambda0 + dl
// (no secant yet).
Outcome Tracer::first_arclength_step(double ds) {
  const Point& last = br_.points.back();
  const std::vector<double> q = fresh_q(last);
  try {
    const double dl = clip_dlambda(dir_ * ds * s_[0]);
    // With the equilibrium re-solved, from the last point itself, not from the tangent: that comes
    // from the bordered preconditioner, not an exact solve, and can be far worse than no
    // predictor (AGARD coarse at 1 deg, M 0.60 -> 0.62: a residual of 8.9e2 against 0.29).
    const auto tangent_or_last = [&] {
      try {
        return tangent_predictor(q, dl);
      } catch (const Error&) {
        return last_point_at(q, dl);
      }
    };
    const Point pred = settles() ? settle(last_point_at(q, dl), {{last.lambda, 1.0}}) : tangent_or_last();
    step_roles_ = roles(false);
    return corrector(pred, q, step_roles_, {1.0 / s_[0], 0.0, 0.0});
  } catch (const Error& e) {
    return Outcome{false, {}, e.what()};
  }
}

// Secant predictor through the last two points, Keller's constraint tau^T (x - x_pred) = 0 in
// the scaled (lambda, mu, omega), and the turn check against jumps.
Outcome Tracer::arclength_step(double ds) {
  const Point& prev = br_.points[br_.points.size() - 2];
  const Point& last = br_.points.back();
  const std::vector<double> q = fresh_q(last);
  const Coords c0 = coords(prev), c1 = coords(last);
  Coords tau{};
  double norm = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    tau[i] = (c1[i] - c0[i]) / s_[i];
    norm += tau[i] * tau[i];
  }
  norm = std::sqrt(norm);
  if (!(norm > 0.0)) return Outcome{false, {}, "the last two points coincide in (lambda, mu, omega): no secant"};
  for (double& t : tau) t /= norm;
  try {
    const double t = 1.0 + ds / norm;  // prev + t (last - prev)
    const Point pred = settle(lerp(prev, last, t, q), {{prev.lambda, 1.0 - t}, {last.lambda, t}});
    step_roles_ = roles(std::abs(tau[1]) > std::abs(tau[0]));  // mu moves more: lambda is the Hopf unknown
    Outcome out = corrector(pred, q, step_roles_, {tau[0] / s_[0], tau[1] / s_[1], tau[2] / s_[2]});
    if (!out.ok) return out;
    const Coords c2 = coords(out.pt);
    double along = 0.0, len = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double d = (c2[i] - c1[i]) / s_[i];
      along += tau[i] * d;
      len += d * d;
    }
    len = std::sqrt(len);
    const double turn = len > 0.0 ? std::acos(std::clamp(along / len, -1.0, 1.0)) * 180.0 / kPi : 180.0;
    if (turn > turn_limit_) {
      out.ok = false;
      out.why = fmt::format("the corrector jumped: its secant turned by {:.1f} deg (> {:.1f}; max_turn_deg = {:.1f})",
                            turn, turn_limit_, o_.max_turn_deg);
    }
    return out;
  } catch (const Error& e) {
    return Outcome{false, {}, e.what()};
  }
}

// A final corrector with lambda = lambda_end, from the interpolation between last and next.
Point Tracer::land(const Point& last, const Point& next, Roles r) {
  if (next.lambda == o_.lambda_end) return next;
  try {
    const std::vector<double> q = fresh_q(last);
    const Point guess = lerp(last, next, (o_.lambda_end - last.lambda) / (next.lambda - last.lambda), q);
    Outcome out = corrector(guess, q, r, {1.0 / s_[0], 0.0, 0.0});
    if (!out.ok) return next;
    out.pt.lambda = o_.lambda_end;  // equal to round-off; make the end point exact
    out.pt.newton_steps += next.newton_steps;
    out.pt.linear_iterations += next.linear_iterations;
    out.pt.landed = true;
    return out.pt;
  } catch (const Error&) {
    return next;  // keep the point past lambda_end
  }
}

// Fold flag, landing, step adaptation, callback; returns false when the trace stops.
bool Tracer::accept(Point pt, double ds, int cuts, double wall_s) {
  const Point& last = br_.points.back();
  if (const int d = sign(pt.lambda - last.lambda); d != 0) {
    pt.fold = d != dir_;
    dir_ = d;
  }
  br_.completed = crosses_end(last, pt);
  if (br_.completed && o_.method != ContinuationMethod::Natural) pt = land(last, pt, step_roles_);
  pt.ds = ds;
  pt.ds_next = next_ds(o_, ds, pt.newton_steps);
  pt.cuts = cuts;
  pt.wall_s = wall_s;
  br_.folds += pt.fold ? 1 : 0;
  br_.points.push_back(std::move(pt));
  const bool go_on = !cb_ || cb_(br_.points.back());
  if (!o_.keep_states && br_.points.size() > 2) {
    Point& old = br_.points[br_.points.size() - 3];
    for (auto* v : {&old.w, &old.P1, &old.P2}) std::vector<double>().swap(*v);
  }
  if (!go_on) {
    if (!br_.completed) {
      br_.stop = BranchStop::callback;
      br_.message = fmt::format("stopped by on_point after {} points", br_.points.size());
    }
    return false;
  }
  return !br_.completed;
}

HopfBranch Tracer::run() {
  using clock = std::chrono::steady_clock;
  const double ds_last = br_.points.back().ds_next;
  double ds = std::clamp(ds_last > 0.0 ? ds_last : o_.ds0, o_.ds_min, o_.ds_max);
  while (true) {
    if (br_.points.size() >= static_cast<std::size_t>(o_.max_points)) {
      br_.stop = BranchStop::max_points;
      br_.message = fmt::format("max_points = {} reached at lambda = {:.6g} before lambda_end = {:.6g}", o_.max_points,
                                br_.points.back().lambda, o_.lambda_end);
      return br_;
    }
    const auto t0 = clock::now();
    const auto try_step = [&](double d) {
      const auto t = clock::now();
      Outcome r = attempt(d);
      if (!r.ok && o_.on_failure)
        o_.on_failure(d, br_.points.back(), std::chrono::duration<double>(clock::now() - t).count(), r.why);
      return r;
    };
    int cuts = 0;
    bool stepped_over = false;
    Outcome out = try_step(ds);
    while (!out.ok) {
      ++cuts;
      ++br_.step_cuts;
      if (ds * 0.5 < o_.ds_min && !stepped_over && o_.method != ContinuationMethod::Natural && br_.points.size() >= 2) {
        // A corner of the discrete branch (a shock moving a cell: the Isogai slab at M 0.81 and
        // 0.83) stalls every corrector that ends near it; a step beyond it may land on the next
        // smooth piece: 4 and then 16 times the last step, with twice the turn allowed.
        stepped_over = true;
        const std::string why = out.why;
        turn_limit_ = std::min(2.0 * o_.max_turn_deg, 89.0);
        for (double f : {4.0, 16.0}) {
          ds = std::min(o_.ds_max, f * std::max(br_.points.back().ds, o_.ds_min));
          out = try_step(ds);
          if (out.ok) break;
        }
        turn_limit_ = o_.max_turn_deg;
        if (out.ok) break;
        out.why = why + fmt::format(" (and the steps over a corner, 4 and 16 times the last: {})", out.why);
        ds = o_.ds_min;
      }
      if (ds * 0.5 < o_.ds_min) {
        const Point& last = br_.points.back();
        br_.stop = BranchStop::step_too_small;
        br_.message = fmt::format(
            "Hopf continuation stopped at lambda = {:.6g}, mu = {:.6g}: step {:.2e} cannot be halved "
            "below ds_min = {:.1e}; last failure: {}",
            last.lambda, last.mu, ds, o_.ds_min, out.why);
        return br_;
      }
      ds *= 0.5;
      out = try_step(ds);
    }
    if (!accept(std::move(out.pt), ds, cuts, std::chrono::duration<double>(clock::now() - t0).count())) return br_;
    ds = br_.points.back().ds_next;
  }
}

}  // namespace detail

namespace {

void check_input(const DynamicalSystem& sys, const std::vector<double>& p, const std::vector<Point>& prev,
                 const ContinuationOptions& o) {
  const std::size_t n = sys.size();
  AEROHOPF_CHECK(p.size() == sys.n_params(), "Hopf continuation: {} parameters given, the system has {}", p.size(),
                 sys.n_params());
  AEROHOPF_CHECK(o.k_mu < p.size() && o.k_lambda < p.size(),
                 "Hopf continuation: k_mu = {} or k_lambda = {} out of range ({} parameters)", o.k_mu, o.k_lambda,
                 p.size());
  AEROHOPF_CHECK(o.k_mu != o.k_lambda, "Hopf continuation: k_mu and k_lambda are both {}", o.k_mu);
  AEROHOPF_CHECK(o.ds_min > 0.0 && o.ds_min <= o.ds0 && o.ds0 <= o.ds_max,
                 "Hopf continuation: need 0 < ds_min <= ds0 <= ds_max, got {}, {}, {}", o.ds_min, o.ds0, o.ds_max);
  AEROHOPF_CHECK(o.target_newton_steps >= 1 && o.max_points >= 2,
                 "Hopf continuation: target_newton_steps = {} and max_points = {} must be >= 1 and >= 2",
                 o.target_newton_steps, o.max_points);
  AEROHOPF_CHECK(o.direction >= -1 && o.direction <= 1, "Hopf continuation: direction = {} must be -1, 0 or +1",
                 o.direction);
  AEROHOPF_CHECK(o.max_turn_deg > 0.0 && o.max_turn_deg < 90.0, "Hopf continuation: max_turn_deg = {} not in (0, 90)",
                 o.max_turn_deg);
  AEROHOPF_CHECK(std::isfinite(o.lambda_end), "Hopf continuation: lambda_end is not finite");
  AEROHOPF_CHECK(o.max_jump >= 0.0, "Hopf continuation: max_jump = {} must be >= 0", o.max_jump);
  AEROHOPF_CHECK(!prev.empty(), "Hopf continuation: no previous point to continue from");
  AEROHOPF_CHECK(o.direction != 0 || o.lambda_end != prev.front().lambda,
                 "Hopf continuation: lambda_end = {} is the start lambda; set direction = +1 or -1", o.lambda_end);
  for (const Point& pt : prev) {
    AEROHOPF_CHECK(pt.w.size() == n && pt.P1.size() == n && pt.P2.size() == n,
                   "Hopf continuation: point at lambda = {} has w {}, P1 {}, P2 {} entries, the state has {}",
                   pt.lambda, pt.w.size(), pt.P1.size(), pt.P2.size(), n);
    AEROHOPF_CHECK(pt.omega > 0.0, "Hopf continuation: point at lambda = {} has omega = {} (need > 0)", pt.lambda,
                   pt.omega);
  }
}

}  // namespace

HopfBranch continue_hopf_branch(const DynamicalSystem& sys, std::vector<double> p,
                                std::vector<HopfBranchPoint> previous, const ContinuationOptions& o,
                                const BranchCallback& on_point) {
  check_input(sys, p, previous, o);
  return Tracer(sys, std::move(p), o, on_point, std::move(previous)).run();
}

HopfBranch trace_hopf_branch(const DynamicalSystem& sys, std::vector<double> p, const HopfResult& start,
                             const ContinuationOptions& o, const BranchCallback& on_point) {
  AEROHOPF_CHECK(start.converged, "trace_hopf_branch: the start is not a converged Hopf point ({})", start.message);
  AEROHOPF_CHECK(o.k_lambda < p.size(), "trace_hopf_branch: k_lambda = {} out of range ({} parameters)", o.k_lambda,
                 p.size());
  HopfBranchPoint pt = branch_start(start, p[o.k_lambda], o.ds0);
  return continue_hopf_branch(sys, std::move(p), {std::move(pt)}, o, on_point);
}

double next_ds(const ContinuationOptions& o, double ds, long newton_steps) {
  const double steps = static_cast<double>(std::max(newton_steps, 1L));
  return std::clamp(ds * std::clamp(o.target_newton_steps / steps, 0.5, 2.0), o.ds_min, o.ds_max);
}

HopfBranchPoint branch_start(const HopfResult& start, double lambda, double ds0) {
  HopfBranchPoint pt;
  pt.lambda = lambda;
  pt.mu = start.mu;
  pt.omega = start.omega;
  pt.w = start.w;
  pt.P1 = start.P1;
  pt.P2 = start.P2;
  pt.ds_next = ds0;
  return pt;
}

}  // namespace aerohopf::stability
