// The aerodynamic transfer matrix H(i omega) of the p-k start (flutter_start.hpp): complex flow
// solves (GMRES on the exact second-order A_ff with the shifted first-order block ILU or
// multigrid), the Chebyshev table over the frequencies and its interpolation.
#include "aerohopf/coupling/flutter_start.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <mutex>
#include <utility>

#include "aerohopf/core/constants.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/sundials/krylov.hpp"
#include "flow_shifted_ilu.hpp"

namespace aerohopf::coupling {

namespace {

using Complex = std::complex<double>;

/// Y = (A - i omega)^{-1} B column by column: GMRES on the real 2N form [[A, omega], [-omega, A]]
/// of the float-stored A2, with the block ILU of the shifted first-order Jacobian as right
/// preconditioner; then mixed-precision refinement: the residual from the exact product (A x for
/// a complex x as the pair [x_re; x_im], in double), and corrections solved with A2 again, until
/// it meets o.rel_tol (A2's rounding alone leaves about 2e-6).
/// The right-hand sides come column by column from `rhs` (b = re + i im), and Y holds the
/// solutions: one n x cols complex matrix in memory, not two (Y on entry is the initial guess
/// when `warm` and of that shape).
/// The columns are independent: exact.size() threads share them (column c on thread
/// c % exact.size(), each with its own exact product, since a product loads the state into its
/// system's fields), and Y is the same whatever the number of threads. `pre` and `rhs` must then
/// be safe to call from several threads at once.
using RhsColumn = std::function<void(Eigen::Index column, double* re, double* im)>;
using Product = std::function<void(const double*, double*)>;
/// The problem shifted_flow_solve's threads share: (A_ff - i omega) y = b in the real 2N form,
/// with the float-stored A2 (null: the exact product) and the shifted block ILU.
struct ShiftedProblem {
  std::size_t n;
  const flow::FloatBlockMatrix* A2;
  const detail::FlowShiftedIlu& pre;
  double omega;
  Eigen::Index cols;
  const RhsColumn& rhs;
  const TransferOptions& o;

  /// The real 2N form [[A, omega], [-omega, A]]: the shift's part added to out = [A in_re; A in_im].
  void add_shift(const double* in, double* out) const {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] += omega * in[n + i];
      out[n + i] -= omega * in[i];
    }
  }
};

double two_norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double e : v) s += e * e;
  return std::sqrt(s);
}

/// One thread's share of shifted_flow_solve: its GMRES, its exact product and its vectors.
class ShiftedColumns {
 public:
  ShiftedColumns(const ShiftedProblem& sp, const Product& product)
      : sp_(sp), product_(product), gmres_(ctx_, static_cast<sundials::index>(2 * sp.n), krylov_options(sp.o)) {}
  /// Solves column c into Y (from Y's column when warm); returns its GMRES iterations.
  int solve(Eigen::Index c, Eigen::MatrixXcd& Y, bool warm);

 private:
  static sundials::KrylovOptions krylov_options(const TransferOptions& o) {
    sundials::KrylovOptions ko;
    ko.restart = o.restart;
    ko.max_iters = o.max_iters;
    ko.rel_tol = o.rel_tol;
    if (o.float_basis) ko.method = sundials::KrylovOptions::Method::FloatGmres;
    return ko;
  }
  void apply(const double* in, double* out) const {
    if (sp_.A2) {
      sp_.A2->multiply(in, out);
      sp_.A2->multiply(in + sp_.n, out + sp_.n);
    } else {
      product_(in, out);
    }
    sp_.add_shift(in, out);
  }
  sundials::KrylovResult gmres(const double* b, double* x) {
    return gmres_.solve([this](const double* in, double* out) { apply(in, out); },
                        [this](const double* in, double* out) { sp_.pre.solve(in, in + sp_.n, out, out + sp_.n); }, b,
                        x);
  }
  int refine(Eigen::Index c, double bn, sundials::KrylovResult& kr);

  const ShiftedProblem& sp_;
  const Product& product_;
  sundials::Context ctx_;
  sundials::KrylovSolver gmres_;
  // The right-hand side b lives in r for the first solves and in dx for each refinement's
  // residual (rhs() forms it again): three vectors of 2n, not four.
  std::vector<double> x_ = std::vector<double>(2 * sp_.n), r_ = std::vector<double>(2 * sp_.n),
                      dx_ = std::vector<double>(2 * sp_.n);
};

/// Mixed-precision refinement of column c's solve x_: the residual from the exact product, and
/// corrections solved with A2 again until it meets o.rel_tol. Returns the corrections' iterations.
int ShiftedColumns::refine(Eigen::Index c, double bn, sundials::KrylovResult& kr) {
  constexpr int kCorrections = 3;
  const std::size_t n2 = 2 * sp_.n;
  int its = 0;
  for (int pass = 0; pass <= kCorrections && kr.converged && bn > 0.0; ++pass) {
    sp_.rhs(c, dx_.data(), dx_.data() + sp_.n);
    product_(x_.data(), r_.data());
    sp_.add_shift(x_.data(), r_.data());
    for (std::size_t i = 0; i < n2; ++i) r_[i] = dx_[i] - r_[i];
    const double rn = two_norm(r_);
    if (rn <= sp_.o.rel_tol * bn) break;
    if (pass == kCorrections)
      fail(
          "flow solve (A_ff - {:.6g}i) y = b (column {}): the mixed-precision refinement left {:.2e} of ||b|| "
          "after {} corrections, asked {:.0e}",
          sp_.omega, c, rn / bn, kCorrections, sp_.o.rel_tol);
    std::fill(dx_.begin(), dx_.end(), 0.0);
    gmres_.set_rel_tol(std::min(0.5, std::max(1e-3, 0.5 * sp_.o.rel_tol * bn / rn)));
    kr = gmres(r_.data(), dx_.data());
    gmres_.set_rel_tol(sp_.o.rel_tol);
    its += kr.iterations;
    for (std::size_t i = 0; i < n2; ++i) x_[i] += dx_[i];
  }
  return its;
}

int ShiftedColumns::solve(Eigen::Index c, Eigen::MatrixXcd& Y, bool warm) {
  const std::size_t n = sp_.n;
  sp_.rhs(c, r_.data(), r_.data() + n);
  const double bn = two_norm(r_);
  for (std::size_t i = 0; i < n; ++i) {
    const Complex g = warm ? Y(static_cast<Eigen::Index>(i), c) : Complex(0.0, 0.0);
    x_[i] = g.real();
    x_[n + i] = g.imag();
  }
  sundials::KrylovResult kr = gmres(r_.data(), x_.data());
  int its = kr.iterations;
  // Restarting from the current x (the true residual) refines a solve whose estimate drifted.
  for (int restart = 0; restart < 3 && !kr.converged && kr.initial_residual > 0.0; ++restart) {
    const double before = kr.final_residual;
    kr = gmres(r_.data(), x_.data());
    its += kr.iterations;
    if (!(kr.final_residual < 0.5 * before)) break;
  }
  its += refine(c, bn, kr);
  if (!kr.converged && kr.initial_residual > 0.0) {
    fail(
        "flow solve (A_ff - {:.6g}i) y = b (column {}): GMRES({}) reached {:.2e} of ||b||, asked {:.0e}, in {} "
        "iterations, restarted from its last iterate 3 times: {}",
        sp_.omega, c, sp_.o.restart, kr.final_residual / bn, sp_.o.rel_tol, its, kr.message);
  }
  for (std::size_t i = 0; i < n; ++i) Y(static_cast<Eigen::Index>(i), c) = Complex(x_[i], x_[n + i]);
  return its;
}

/// A2 null: GMRES applies the exact product itself (no stored operator; the refinement then has nothing to do).
void shifted_flow_solve(std::size_t n, const flow::FloatBlockMatrix* A2, const detail::FlowShiftedIlu& pre,
                        double omega, Eigen::Index cols, const RhsColumn& rhs, const TransferOptions& o,
                        long& iterations, const std::vector<Product>& exact, Eigen::MatrixXcd& Y, bool warm) {
  warm = warm && Y.rows() == static_cast<Eigen::Index>(n) && Y.cols() == cols;
  if (!warm) Y.resize(static_cast<Eigen::Index>(n), cols);
  const ShiftedProblem sp{n, A2, pre, omega, cols, rhs, o};
  std::mutex report;
  int finished = 0;
  // Columns first, first + stride, ...: returns their GMRES iterations.
  const auto solve_columns = [&](Eigen::Index first, Eigen::Index stride, const Product& product) {
    ShiftedColumns solver(sp, product);
    long done = 0;
    for (Eigen::Index c = first; c < cols; c += stride) {
      const int its = solver.solve(c, Y, warm);
      done += its;
      if (o.column_done) {
        const std::lock_guard<std::mutex> lock(report);
        o.column_done(omega, ++finished, static_cast<int>(cols), its);
      }
    }
    return done;
  };
  const Eigen::Index threads = std::min<Eigen::Index>(static_cast<Eigen::Index>(exact.size()), cols);
  std::vector<std::future<long>> others;
  for (Eigen::Index t = 1; t < threads; ++t)
    others.push_back(
        std::async(std::launch::async, solve_columns, t, threads, std::cref(exact[static_cast<std::size_t>(t)])));
  // Every thread is waited for before an error leaves (the first one found is reported).
  std::exception_ptr error;
  try {
    iterations += solve_columns(0, std::max<Eigen::Index>(threads, 1), exact.front());
  } catch (...) {
    error = std::current_exception();
  }
  for (auto& f : others) {
    try {
      iterations += f.get();
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace

AeroTransfer::AeroTransfer(const AeroelasticSystem& sys, const double* w0, double omega_min, double omega_max,
                           const TransferOptions& o, const Progress& progress, TransferStore store)
    : sys_(sys), w0_(w0, w0 + sys.size()), opts_(o), store_(std::move(store)) {
  AEROHOPF_CHECK(o.points >= 2, "the aerodynamic transfer table needs at least 2 frequencies, got {}", o.points);
  AEROHOPF_CHECK(omega_min >= 0.0 && omega_max > omega_min,
                 "the aerodynamic transfer table needs 0 <= omega_min < omega_max, got [{}, {}]", omega_min, omega_max);
  AEROHOPF_CHECK(o.order == 1 || o.order == 2, "the aerodynamic transfer table's Jacobian order must be 1 or 2, got {}",
                 o.order);
  // The operator and the first-order Jacobian for the block ILU, both stored in float (the
  // operator's 6e-8 relative rounding moves the crossing by about 1e-7; the Hopf solve then
  // converges on the exact products). A first-order table's operator is the ILU's matrix.
  // Order 2 keeps only the operator and assembles the first-order Jacobian again for each
  // frequency's block ILU (0.15 s on AGARD coarse, against 17 MB kept).
  // Without the stored operator (o.stored_operator false, order 2), GMRES applies the exact
  // (dual-number) product: 31 MB less on AGARD coarse, each iteration dearer.
  if (o.stored_operator || o.order == 1) {
    A_ = flow::FloatBlockMatrix(flow::jacobian_pattern(sys.flow(), o.order));
    sys.flow_jacobian(w0, o.order, A_);
  }
  sys.structure_derivatives(w0, &Afs_, &dQds_);
  dQdw_ = sys.force_flow_jacobian(w0);
  AEROHOPF_CHECK(o.threads >= 1, "the aerodynamic transfer table needs at least 1 thread, got {}", o.threads);
  // (FlowShiftedIlu's filled solve has scratch of its own: one thread.)
  const int threads = o.preconditioner_fill > 0 ? 1 : std::min(o.threads, static_cast<int>(Afs_.cols() / 2));
  for (int t = 1; t < threads; ++t) copies_.push_back(std::make_unique<AeroelasticSystem>(sys));
  // Chebyshev-Lobatto nodes, ascending, and their barycentric weights (-1)^j, halved at the ends.
  // The effective H's damping part Im G / omega has no value at omega = 0: the table then starts
  // at 1 % of omega_max.
  if (omega_min == 0.0) omega_min = 0.01 * omega_max;
  const int N = o.points;
  for (int j = 0; j < N; ++j) {
    const double x = -std::cos(kPi * j / (N - 1));
    nodes_.push_back(omega_min + 0.5 * (x + 1.0) * (omega_max - omega_min));
    weights_.push_back((j % 2 == 0 ? 1.0 : -1.0) * (j == 0 || j == N - 1 ? 0.5 : 1.0));
  }
  nodes_.front() = omega_min;
  nodes_.back() = omega_max;
  // Ascending frequencies, each flow solve started from the previous frequency's solution.
  TransferOptions table = opts_;
  table.rel_tol = std::max(opts_.rel_tol, opts_.table_rel_tol);
  Eigen::MatrixXcd Y;
  for (int j = 0; j < N; ++j) {
    const double omega = nodes_[static_cast<std::size_t>(j)];
    const long before = iterations_;
    Eigen::MatrixXcd H;
    const bool stored = store_.lookup && store_.lookup(omega, H);
    if (!stored) {
      H = solve_transfer(omega, table, Y);
      if (store_.store) store_.store(omega, H);
    }
    H_.push_back(std::move(H));
    if (progress) progress(j, omega, stored ? -1 : static_cast<int>(iterations_ - before));
  }
}

AeroTransfer::~AeroTransfer() = default;
AeroTransfer::AeroTransfer(AeroTransfer&&) noexcept = default;

const detail::FlowShiftedIlu& AeroTransfer::preconditioner(double omega) const {
  // The multigrid cycle's levels and coarse operators serve every frequency (R P = I: the shift
  // is the same on each level), so only its smoothers are factored again: AGARD medium, the
  // first-order Jacobian and the Galerkin products are then built once, not once per frequency.
  if (pre_ && pre_->refactor(Complex(0.0, omega), sys_.flow())) return *pre_;
  pre_.reset();
  if (opts_.order == 1) {
    pre_ = std::make_unique<detail::FlowShiftedIlu>(A_, Complex(0.0, omega), sys_.flow(), 0, opts_.multigrid);
    return *pre_;
  }
  // (The second-order operator's own blocks on this stencil instead: GMRES(20) stalls at 0.97 of
  // ||b|| on AGARD coarse at the lowest table frequency. The first-order Jacobian it is.)
  const int fill = opts_.preconditioner_fill;
  pre_ = std::make_unique<detail::FlowShiftedIlu>(detail::first_order_flow_jacobian(sys_, w0_.data(), fill),
                                                  Complex(0.0, omega), sys_.flow(), fill, opts_.multigrid);
  return *pre_;
}

std::vector<std::function<void(const double*, double*)>> AeroTransfer::exact_products() const {
  const std::size_t n = sys_.n_flow();
  std::vector<std::function<void(const double*, double*)>> products;
  for (std::size_t t = 0; t <= copies_.size(); ++t) {
    const AeroelasticSystem& sys = t == 0 ? sys_ : *copies_[t - 1];
    products.emplace_back([this, &sys, n](const double* in, double* out) {
      sys.flow_jacobian_product(w0_.data(), opts_.order, in, in + n, out, out + n);
    });
  }
  return products;
}

Eigen::MatrixXcd AeroTransfer::evaluate(double omega) const {
  // From the last evaluation's response: AGARD coarse, the refinement's second and third
  // evaluations then start 1e-4 off instead of at zero.
  Eigen::MatrixXcd H;
  if (store_.lookup && store_.lookup(omega, H)) return H;  // (flow_response() then starts cold)
  H = solve_transfer(omega, opts_, last_Y_);
  if (store_.store) store_.store(omega, H);
  return H;
}

Eigen::MatrixXcd AeroTransfer::solve_transfer(double omega, const TransferOptions& o, Eigen::MatrixXcd& Y) const {
  AEROHOPF_CHECK(omega > 0.0, "the effective transfer matrix needs omega > 0, got {}", omega);
  const Eigen::Index n = Afs_.cols() / 2;
  const Complex iw(0.0, omega);
  // Structural motion x_s = [q; i omega q]: the flow responds to A_fs,q + i omega A_fs,qdot.
  // Column c of b = A_fs,q + i omega A_fs,qdot, formed as it is solved.
  shifted_flow_solve(
      sys_.n_flow(), operator_matrix(), preconditioner(omega), omega, n,
      [&](Eigen::Index c, double* re, double* im) {
        for (Eigen::Index i = 0; i < Afs_.rows(); ++i) {
          re[i] = Afs_(i, c);
          im[i] = omega * Afs_(i, n + c);
        }
      },
      o, iterations_, exact_products(), Y, true);
  solves_ += static_cast<int>(n);
  const Eigen::MatrixXcd G =
      dQds_.leftCols(n).cast<Complex>() + iw * dQds_.rightCols(n).cast<Complex>() - dQdw_.cast<Complex>() * Y;
  Eigen::MatrixXcd H(G.rows(), 2 * n);
  H.leftCols(n) = G.real().cast<Complex>();
  H.rightCols(n) = (G.imag() / omega).cast<Complex>();
  return H;
}

Eigen::VectorXcd AeroTransfer::flow_response(double omega, const Eigen::VectorXcd& xs) const {
  AEROHOPF_CHECK(xs.size() == Afs_.cols(), "flow_response: {} structural values given, the system has {}", xs.size(),
                 Afs_.cols());
  const Eigen::VectorXcd b = Afs_.cast<Complex>() * xs;
  ++solves_;
  // Column c of last_Y_ answers x_s = [e_c; i omega' e_c]; an eigenvector has x_s = [q; lambda q]
  // with lambda near i omega, so last_Y_ q is the response up to the frequency's change.
  const Eigen::Index n = Afs_.cols() / 2;
  Eigen::MatrixXcd Y;
  const bool warm = last_Y_.cols() == n && last_Y_.rows() == static_cast<Eigen::Index>(sys_.n_flow());
  if (warm) Y = last_Y_ * xs.head(n);
  Eigen::MatrixXcd().swap(last_Y_);
  shifted_flow_solve(
      sys_.n_flow(), operator_matrix(), preconditioner(omega), omega, 1,
      [&](Eigen::Index, double* re, double* im) {
        for (Eigen::Index i = 0; i < b.size(); ++i) {
          re[i] = b[i].real();
          im[i] = b[i].imag();
        }
      },
      opts_, iterations_, exact_products(), Y, warm);
  return -Y.col(0);
}

Eigen::MatrixXcd AeroTransfer::at(double omega) const {
  const double span = omega_max() - omega_min();
  if (!(omega >= omega_min() - 1e-12 * span && omega <= omega_max() + 1e-12 * span))
    fail("H(i omega) asked at omega = {:.6g}, outside the tabulated [{:.6g}, {:.6g}]", omega, omega_min(), omega_max());
  Eigen::MatrixXcd num = Eigen::MatrixXcd::Zero(H_[0].rows(), H_[0].cols());
  double den = 0.0;
  for (std::size_t j = 0; j < nodes_.size(); ++j) {
    const double d = omega - nodes_[j];
    if (std::abs(d) <= 1e-15 * std::max(1.0, span)) return H_[j];
    const double c = weights_[j] / d;
    num += c * H_[j];
    den += c;
  }
  return num / den;
}

}  // namespace aerohopf::coupling
