// pseudo_transient: the PTC loop over a problem's hooks (stability/pseudo_transient.hpp).
#include "aerohopf/stability/pseudo_transient.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"

namespace aerohopf::stability {

namespace {

/// The loop's state: the current and trial states and residuals, h, the counters of cuts and of
/// steps without a new minimum, and the result being built.
class Loop {
 public:
  Loop(const PseudoTransientProblem& pb, std::vector<double>& w, const PseudoTransientOptions& o)
      : pb_(pb), o_(o), w_(w), n_(w.size()), r_(n_), rt_(n_), dw_(n_), wt_(n_) {
    AEROHOPF_CHECK(pb.residual && pb.norm && pb.solve && pb.next_size,
                   "pseudo_transient: the residual, norm, solve and next_size hooks are required");
  }

  PseudoTransientResult run(const std::function<void(const PtcStep&)>& progress);

 private:
  enum class Outcome { Accepted, Retry, Stop };

  PtcNorm evaluate(const std::vector<double>& w, std::vector<double>& r) const {
    pb_.residual(w, r);
    return pb_.norm(r);
  }
  std::string where(const char* sep) const { return pb_.describe ? sep + pb_.describe(r_, rn_) : std::string(); }
  void set_drop() { res_.drop_orders = std::log10(res_.residual0 / std::max(rn_.value, 1e-300)); }
  Outcome take_step(int step, PtcStep& st);
  bool stalled();

  const PseudoTransientProblem& pb_;
  const PseudoTransientOptions& o_;
  std::vector<double>& w_;
  std::size_t n_;
  std::vector<double> r_, rt_, dw_, wt_;
  PtcNorm rn_;
  PseudoTransientResult res_;
  double size_ = 0.0;
  int cuts_ = 0, stage_ = 0, since_best_ = 0;
  double best_ = 1e300;
  bool retry_ = false;
};

/// One step: the linear solve, the relaxed trial, its acceptance (else h is cut), h's law.
Loop::Outcome Loop::take_step(int step, PtcStep& st) {
  st.step = step;
  st.stage = stage_;
  st.residual = rn_.value;
  st.size = size_;
  std::fill(dw_.begin(), dw_.end(), 0.0);
  const PtcLinearResult lin = pb_.solve(w_, r_, PtcStepInfo{step, size_, retry_}, dw_);
  st.linear_iterations = lin.iterations;
  st.linear_drop = lin.drop;
  res_.linear_iterations += lin.iterations;

  st.relaxation = pb_.relaxation ? pb_.relaxation(w_, dw_) : 1.0;
  for (std::size_t i = 0; i < n_; ++i) wt_[i] = w_[i] + st.relaxation * dw_[i];
  bool ok = !pb_.admissible || pb_.admissible(wt_);
  PtcNorm rt;
  if (ok) {
    rt = evaluate(wt_, rt_);
    ok = std::isfinite(rt.value) && rt.value < o_.max_residual_growth * rn_.value;
  }
  if (!ok) {
    if (++cuts_ > o_.max_retries) {
      res_.status = PtcStatus::Failed;
      res_.message = fmt::format("step {} failed at {} {:.3g} after {} {} cuts ({}: {}){}", step, o_.size_name, size_,
                                 o_.max_retries, o_.size_name, o_.linear_name, lin.message.empty() ? "ok" : lin.message,
                                 where(": "));
      return Outcome::Stop;
    }
    size_ *= o_.cut;
    retry_ = true;
    return Outcome::Retry;
  }
  cuts_ = 0;
  retry_ = false;
  size_ = pb_.next_size(PtcAccepted{size_, rn_.value, rt.value, st.relaxation, &lin});
  w_.swap(wt_);
  r_.swap(rt_);
  rn_ = rt;
  return Outcome::Accepted;
}

/// At the largest h the residual can only fall to its round-off floor: a stall is a run of steps
/// without a new minimum, counted from stall_size on, and at any h for steps whose linear solve
/// made next to no progress (such a step leaves w as it was and would be repeated to max_steps).
bool Loop::stalled() {
  if (rn_.value < best_) {
    best_ = rn_.value;
    since_best_ = 0;
    return false;
  }
  const double linear_drop = res_.history.back().linear_drop;
  if (o_.stall_steps > 0 && (size_ >= o_.stall_size || linear_drop > o_.stall_linear_drop) &&
      ++since_best_ >= o_.stall_steps) {
    const double target = std::max(res_.residual0 * std::pow(10.0, -o_.drop_orders), o_.target_residual);
    res_.status = PtcStatus::Stalled;
    res_.message = fmt::format(
        "stalled at {} {:.3g}: no new residual minimum in {} steps (residual {:.3e}, best {:.3e}, target {:.3e}){}",
        o_.size_name, size_, o_.stall_steps, rn_.value, best_, target, where("; "));
    return true;
  }
  return false;
}

PseudoTransientResult Loop::run(const std::function<void(const PtcStep&)>& progress) {
  const Stopwatch own;
  const Stopwatch& clock = o_.clock ? *o_.clock : own;
  rn_ = evaluate(w_, r_);
  res_.residual0 = rn_.value;
  if (!std::isfinite(rn_.value)) {
    res_.message = "the initial residual is not finite" + where(": ");
    return std::move(res_);
  }
  size_ = o_.size_start;
  res_.status = PtcStatus::MaxSteps;
  for (int step = 1; step <= o_.max_steps; ++step) {
    res_.residual = rn_.value;
    set_drop();
    const PtcStage stage = pb_.stage ? pb_.stage(res_.drop_orders, size_) : PtcStage::Final;
    if (stage == PtcStage::Final &&
        (res_.drop_orders >= o_.drop_orders || (o_.target_residual > 0.0 && rn_.value <= o_.target_residual))) {
      res_.status = PtcStatus::Converged;
      break;
    }
    if (stage == PtcStage::Switched) {
      rn_ = evaluate(w_, r_);
      res_.residual0 = std::max(res_.residual0, rn_.value);
      ++stage_;
      continue;
    }
    PtcStep st;
    const Outcome out = take_step(step, st);
    if (out == Outcome::Stop) break;
    if (out == Outcome::Retry) continue;
    res_.steps = step;
    st.wall_s = clock.seconds();
    res_.history.push_back(st);
    if (progress) progress(st);
    if (stalled()) break;
  }
  res_.converged = res_.status == PtcStatus::Converged;
  res_.residual = rn_.value;
  res_.size = size_;
  set_drop();
  if (res_.status == PtcStatus::MaxSteps)
    res_.message = fmt::format("not converged in {} steps: residual dropped {:.2f} of {:.1f} orders{}", o_.max_steps,
                               res_.drop_orders, o_.drop_orders, where("; "));
  return std::move(res_);
}

}  // namespace

PseudoTransientResult pseudo_transient(const PseudoTransientProblem& problem, std::vector<double>& w,
                                       const PseudoTransientOptions& options,
                                       const std::function<void(const PtcStep&)>& progress) {
  return Loop(problem, w, options).run(progress);
}

}  // namespace aerohopf::stability
