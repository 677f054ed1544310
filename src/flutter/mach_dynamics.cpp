// MachDynamics: the aeroelastic system at any Mach number behind one DynamicalSystem, with the
// derivative in Mach by central differences of the right-hand side.
#include "aerohopf/flutter/mach_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"

namespace aerohopf::flutter {

namespace {

/// Keeps the system a shifted solver was built from alive while the solver lives.
class HeldSolver final : public stability::ShiftedSolver {
 public:
  HeldSolver(std::shared_ptr<const void> hold, std::unique_ptr<stability::ShiftedSolver> s)
      : hold_(std::move(hold)), s_(std::move(s)) {}
  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) override {
    s_->solve(r_re, r_im, z_re, z_im);
  }

 private:
  std::shared_ptr<const void> hold_;
  std::unique_ptr<stability::ShiftedSolver> s_;
};

}  // namespace

MachDynamics::MachDynamics(const HopfModel& model, std::function<double(double)> speed_of_mach,
                           coupling::ShiftedSolveOptions options, std::size_t kept)
    : model_(model),
      speed_of_mach_(std::move(speed_of_mach)),
      options_(options),
      kept_(std::max<std::size_t>(kept, 1)) {
  const auto e = entry(model.fopts.mach);
  n_ = e->sys->size();
  n_flow_ = e->sys->n_flow();
}

std::string MachDynamics::param_name(std::size_t k) const {
  static const char* names[] = {"mu", "U/U_ref", "Mach"};
  return k < 3 ? names[k] : "p" + std::to_string(k);
}

std::shared_ptr<const MachDynamics::Entry> MachDynamics::entry(double mach) const {
  AEROHOPF_CHECK(std::isfinite(mach) && mach > 0.0, "the Mach number must be positive, got {}", mach);
  const auto it = std::find_if(cache_.begin(), cache_.end(), [&](const auto& e) { return e->mach == mach; });
  if (it != cache_.end()) {
    std::rotate(it, it + 1, cache_.end());
    return cache_.back();
  }
  auto sys = model_.system(mach);
  auto dyn = std::make_unique<coupling::AeroelasticDynamics>(*sys, options_);
  insert(mach, std::move(sys), std::move(dyn));
  return cache_.back();
}

void MachDynamics::insert(double mach, std::unique_ptr<coupling::AeroelasticSystem> sys,
                          std::unique_ptr<coupling::AeroelasticDynamics> dyn) const {
  auto e = std::make_shared<Entry>();
  e->mach = mach;
  e->sys = std::move(sys);
  e->dyn = std::move(dyn);
  if (cache_.size() >= kept_) cache_.erase(cache_.begin());
  cache_.push_back(std::move(e));
}

void MachDynamics::adopt(double mach, std::unique_ptr<coupling::AeroelasticSystem> sys,
                         std::unique_ptr<coupling::AeroelasticDynamics> dyn) {
  AEROHOPF_CHECK(sys && dyn && sys->size() == n_, "MachDynamics::adopt: no system, or not of {} unknowns", n_);
  cache_.erase(std::remove_if(cache_.begin(), cache_.end(), [&](const auto& e) { return e->mach == mach; }),
               cache_.end());
  insert(mach, std::move(sys), std::move(dyn));
}

const coupling::AeroelasticDynamics& MachDynamics::at(double mach) const { return *entry(mach)->dyn; }

std::vector<double> MachDynamics::inner_params(const std::vector<double>& p) const {
  AEROHOPF_CHECK(p.size() == 3, "MachDynamics takes p = {{mu, r, M}}, got {} parameters", p.size());
  return {p[0], speed_of_mach_ ? speed_of_mach_(p[2]) : p[1]};
}

void MachDynamics::rhs(const double* w, const std::vector<double>& p, double* f) const {
  at(p[2]).rhs(w, inner_params(p), f);
}

void MachDynamics::jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const {
  at(p[2]).jacobian_times(w, inner_params(p), x, y);
}

void MachDynamics::jacobian_times2(const double* w, const std::vector<double>& p, const double* x1, const double* x2,
                                   double* y1, double* y2) const {
  at(p[2]).jacobian_times2(w, inner_params(p), x1, x2, y1, y2);
}

void MachDynamics::newton_jacobian_times2(const double* w, const std::vector<double>& p, const double* x1,
                                          const double* x2, double* y1, double* y2) const {
  at(p[2]).newton_jacobian_times2(w, inner_params(p), x1, x2, y1, y2);
}

void MachDynamics::param_derivative(const double* w, const std::vector<double>& p, std::size_t k, double* df) const {
  AEROHOPF_CHECK(k < 3, "MachDynamics has 3 parameters (mu, U/U_ref, Mach), asked for parameter {}", k);
  if (k == 0 || (k == 1 && !speed_of_mach_)) {
    at(p[2]).param_derivative(w, inner_params(p), k, df);
    return;
  }
  if (k == 1) {  // r follows M: R does not depend on p[1]
    std::fill(df, df + n_, 0.0);
    return;
  }
  // dR/dM (with U(M) when tabulated) by central differences; h as the default's.
  const double h = 6e-6 * (1.0 + std::abs(p[2]));
  std::vector<double> pp = p, fm(n_);
  pp[2] = p[2] + h;
  rhs(w, pp, df);
  pp[2] = p[2] - h;
  rhs(w, pp, fm.data());
  for (std::size_t i = 0; i < n_; ++i) df[i] = (df[i] - fm[i]) / (2.0 * h);
}

bool MachDynamics::sparse_jacobian(const double* w, const std::vector<double>& p, stability::JacobianLevel level,
                                   Eigen::SparseMatrix<double>& A) const {
  return at(p[2]).sparse_jacobian(w, inner_params(p), level, A);
}

std::unique_ptr<stability::ShiftedSolver> MachDynamics::shifted_solver(const double* w, const std::vector<double>& p,
                                                                       std::complex<double> sigma,
                                                                       stability::JacobianLevel level) const {
  const std::shared_ptr<const Entry> e = entry(p[2]);
  auto s = e->dyn->shifted_solver(w, inner_params(p), sigma, level);
  if (!s) return nullptr;
  return std::make_unique<HeldSolver>(e, std::move(s));
}

}  // namespace aerohopf::flutter
