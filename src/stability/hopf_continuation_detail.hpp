#pragma once
// Internal: the pieces of the Hopf-branch continuation that its corrector and its tracer share.
// The corrector is Newton-Krylov (KINSOL) on the extended system
// F(x) = [R_A(u; p_b); a^T (x - x_ref)] with x = (u, p_b): u the HopfOperator unknown with one of
// (mu, lambda) in its parameter slot, p_b the other, and a the arclength (or a natural, lambda =
// const) constraint. The preconditioner borders the HopfOperator one by the column dR_A/dp_b.
// At a fold in lambda, mu does not move the critical eigenvalue, so the HopfOperator with mu as
// unknown is singular there; the roles of mu and lambda swap when the branch moves more in mu.
// The sequenced corrector solves the equilibrium first at each step, then takes a Newton step on
// the reduced extended system about it with the parameter columns' total derivatives.
// hopf_extended.cpp: the branch-point algebra, the extended system and its Newton corrector;
// hopf_sequenced.cpp: the sequenced corrector; hopf_continuation.cpp and hopf_natural.cpp: the
// continuation loop (Tracer).
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "aerohopf/stability/hopf_continuation.hpp"
#include "aerohopf/stability/newton_krylov.hpp"
#include "hopf_operator.hpp"

namespace aerohopf::stability::detail {

using Point = HopfBranchPoint;
using Coords = std::array<double, 3>;  // (lambda, mu, omega)

inline Coords coords(const Point& pt) { return {pt.lambda, pt.mu, pt.omega}; }

/// P <- c P with the complex c that gives q^T P1 = 0, q^T P2 = 1.
void normalise(const std::vector<double>& q, Point& pt);
/// The next corrector's q from the last point.
std::vector<double> fresh_q(const Point& pt);
/// a + t (b - a) in every component, both P first normalised by q.
Point lerp(Point a, Point b, double t, const std::vector<double>& q);

// Which parameter the HopfOperator solves for (its mu slot), and which one borders it.
struct Roles {
  std::size_t k_op, k_border;
  bool swapped;  // k_op = k_lambda
};

// The extended system on x = (u, p_border) with the constraint row a^T (x - x_ref).
class Extended {
 public:
  Extended(const DynamicalSystem& sys, std::vector<double> p, const Point& pt, const std::vector<double>& q,
           const ContinuationOptions& o, Roles r)
      : op_(sys, with_params(p, pt, o), guess(pt, q, r), op_options(o, r), o.hopf.preconditioner_level),
        roles_(r),
        n_(op_.size()),
        p_(with_params(std::move(p), pt, o)),
        n_state_(sys.size()) {
    if (op_.full()) direction_ = o.hopf.equilibrium_direction;
    for (auto* v : {&a_, &xref_, &col_, &zc_, &t_, &f_}) v->assign(n_ + 1, 0.0);
  }
  std::size_t size() const { return n_ + 1; }
  std::size_t index(int c) const {  // of lambda (0), mu (1), omega (2) in x
    if (c == 2) return n_ - 1;
    return (c == 0) == roles_.swapped ? n_ - 2 : n_;
  }
  std::vector<double> pack(const Point& pt, const std::vector<double>& q) const {
    std::vector<double> x = op_.pack(guess(pt, q, roles_));
    x.push_back(roles_.swapped ? pt.mu : pt.lambda);
    return x;
  }
  Point unpack(const std::vector<double>& x) const {
    HopfResult r;
    op_.unpack(x, r);
    Point pt;
    pt.lambda = x[index(0)];
    pt.mu = x[index(1)];
    pt.omega = r.omega;
    pt.w = std::move(r.w);
    pt.P1 = std::move(r.P1);
    pt.P2 = std::move(r.P2);
    return pt;
  }
  /// Constraint sum_c weight_c (x_c - ref_c) over c = lambda, mu, omega.
  void set_constraint(const Coords& weight, const std::vector<double>& x_ref) {
    std::fill(a_.begin(), a_.end(), 0.0);
    for (int c = 0; c < 3; ++c) a_[index(c)] = weight[static_cast<std::size_t>(c)];
    xref_ = x_ref;
  }
  void residual(const double* x, double* f) {
    op_.set_param(roles_.k_border, x[n_]);
    op_.residual(x, f);
    f[n_] = 0.0;
    for (std::size_t i = 0; i <= n_; ++i) f[n_] += a_[i] * (x[i] - xref_[i]);
  }
  void jacobian_times(const double* x, const double* v, double* jv) {
    border_column(x);
    op_.set_param(roles_.k_border, x[n_]);
    op_.jacobian_times(x, v, jv);
    jv[n_] = 0.0;
    for (std::size_t i = 0; i < n_; ++i) jv[i] += col_[i] * v[n_];
    for (std::size_t i = 0; i <= n_; ++i) jv[n_] += a_[i] * v[i];
  }
  void setup(const double* x);
  void precondition(const double* r, double* z);
  /// M^{-1} dR_A/dp_border at the setup point: u moves by -zc per unit p_border along the branch.
  const std::vector<double>& border_solution() const { return zc_; }
  /// Adds c to the border column dR_A/dp_border (before setup): the sequenced corrector's change
  /// of the eigenvector rows through the equilibrium, (A P)_w dw/dp_border.
  void add_to_border_column(std::vector<double> c) {
    extra_ = std::move(c);
    col_x_.clear();
  }
  /// Adds c (the eigenvector rows, 2 n) to the Hopf operator's own parameter column (its mu slot;
  /// reduced form, as the sequenced corrector's).
  void add_to_op_column(const std::vector<double>& c) {
    const std::size_t n = (n_ - 2) / 2;
    op_.add_to_mu_column(std::vector<double>(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n)),
                         std::vector<double>(c.begin() + static_cast<std::ptrdiff_t>(n),
                                             c.begin() + static_cast<std::ptrdiff_t>(2 * n)));
  }
  /// d1 + i d2 = (A P)_w dw at x (the reduced form's w0): see HopfOperator::state_derivative.
  void state_derivative(const double* x, const double* dw, double* d1, double* d2) {
    op_.set_param(roles_.k_border, x[n_]);
    op_.state_derivative(x, dw, d1, d2);
  }

 private:
  static std::vector<double> with_params(std::vector<double> p, const Point& pt, const ContinuationOptions& o) {
    p[o.k_lambda] = pt.lambda;
    p[o.k_mu] = pt.mu;
    return p;
  }
  static HopfGuess guess(const Point& pt, const std::vector<double>& q, Roles r) {
    return HopfGuess{pt.w, pt.P1, pt.P2, q, r.swapped ? pt.lambda : pt.mu, pt.omega};
  }
  static HopfOptions op_options(const ContinuationOptions& o, Roles r) {
    HopfOptions h = o.hopf;
    h.k_mu = r.k_op;
    return h;
  }
  void border_column(const double* x);
  void border_solve(const double* x);

  detail::HopfOperator op_;
  Roles roles_;
  std::size_t n_;
  std::vector<double> p_;  // the parameters, p_border's as at construction
  std::size_t n_state_;
  EquilibriumDirection direction_;  // HopfOptions::equilibrium_direction, for the full form
  std::vector<double> a_, xref_, col_, col_x_, zc_, t_, f_, extra_;
  double denom_ = 0.0;
};

/// A corrector's result: the point when ok, else why not.
struct Outcome {
  bool ok = false;
  Point pt;
  std::string why;
};

/// The checks of solve_hopf on a corrected point: "" if it passes, else why not.
std::string verify(const DynamicalSystem& sys, const std::vector<double>& p, const ContinuationOptions& o, Point& pt);
/// The Hopf solve's Newton options with the scales extended by the border parameter's.
NewtonOptions extended_newton(NewtonOptions no, std::size_t n_op);
/// Newton from x on the extended system; never throws for a failed solve.
Outcome correct(const DynamicalSystem& sys, const std::vector<double>& p, const ContinuationOptions& o, Extended& ex,
                std::vector<double> x);
/// The sequenced corrector from pt with the constraint weight^T (x - x_pt) = 0 (reduced form);
/// never throws for a failed solve.
Outcome correct_sequenced(const DynamicalSystem& sys, const std::vector<double>& p0, const ContinuationOptions& o,
                          Point pt, const std::vector<double>& q, Roles r, const Coords& weight);

inline int sign(double v) { return (v > 0.0) - (v < 0.0); }

/// The continuation loop and its state: the points so far, the scales, the lambda direction.
/// hopf_continuation.cpp: the loop, the arclength steps and the landing; hopf_natural.cpp: the
/// natural steps.
class Tracer {
 public:
  Tracer(const DynamicalSystem& sys, std::vector<double> p, const ContinuationOptions& o, const BranchCallback& cb,
         std::vector<Point> previous);
  HopfBranch run();

 private:
  Outcome attempt(double ds);
  Outcome natural_step(double ds);
  /// The natural step's guess at lambda: the secant through the last two points, else the
  /// tangent at the last one (the last point itself with a natural_equilibrium hook).
  Point natural_guess(const std::vector<double>& q, double lambda);
  /// The natural step's prediction of the step after it (NaturalStep::lambda_next).
  double natural_next(double lambda, double ds) const;
  /// Why the natural step's converged point pt jumped from the guess g; "" if it did not.
  std::string natural_jump(const Point& pt, const Point& g) const;
  Outcome first_arclength_step(double ds);
  Outcome arclength_step(double ds);
  /// The corrector from pred with the constraint weight^T (x - x_pred) = 0.
  Outcome corrector(const Point& pred, const std::vector<double>& q, Roles r, const Coords& weight);
  Point tangent_predictor(const std::vector<double>& q, double dl);
  Point last_point_at(const std::vector<double>& q, double dl) const;
  Point settle(const Point& pred, const std::vector<std::pair<double, double>>& blend);
  bool settles() const { return o_.predict_equilibrium && o_.method == ContinuationMethod::PseudoArclength; }
  Point land(const Point& last, const Point& next, Roles roles);
  bool crosses_end(const Point& last, const Point& next) const {
    return last.lambda != o_.lambda_end && (next.lambda - o_.lambda_end) * (last.lambda - o_.lambda_end) <= 0.0;
  }
  double clip_dlambda(double dl) const {  // so that a lambda step lands on lambda_end, not past it
    const double to_end = o_.lambda_end - br_.points.back().lambda;
    return sign(to_end) == sign(dl) && std::abs(dl) >= std::abs(to_end) ? to_end : dl;
  }
  Roles roles(bool swapped) const {
    return swapped ? Roles{o_.k_lambda, o_.k_mu, true} : Roles{o_.k_mu, o_.k_lambda, false};
  }
  bool accept(Point pt, double ds, int cuts, double wall_s);

  const DynamicalSystem& sys_;
  std::vector<double> p_;
  ContinuationOptions o_;
  const BranchCallback& cb_;
  Coords s_;
  int dir_ = 1;
  Roles step_roles_{0, 0, false};  // of the last successful arclength corrector
  double turn_limit_ = 0.0;        // max_turn_deg, raised for the steps over a corner
  HopfBranch br_;
};

}  // namespace aerohopf::stability::detail
