#pragma once
// The checkpoint of a flutter point's long stages, for `aerohopf hopf
// --resume`. DIR/checkpoint/point.json holds the problem's identity (as the trace's checkpoint),
// the steady solve's progress and every H(i omega) the p-k start's flow solves gave (each table
// frequency and each direct evaluation); DIR/checkpoint/steady.bin the steady flow (converged, or
// the last iterate saved while it ran); DIR/checkpoint/start.bin the eigen start's guess. A resume refuses a checkpoint
// of another problem and a corrupt, truncated or non-finite one, with one line naming the file.
#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/coupling/flutter_start.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/stability/hopf_system.hpp"

namespace aerohopf::flutter {

class PointCheckpoint {
 public:
  /// The steady solve as far as the checkpoint has it.
  struct Steady {
    std::vector<double> wf;  ///< the flow state (empty: nothing saved)
    bool converged = false;
    int order = 2;           ///< the residual's order at the saved iterate
    double cfl = 0.0;        ///< the CFL of the saved iterate's step
    double residual0 = 0.0;  ///< the solve's initial residual (its orders count from there)
    double elapsed_s = 0.0;  ///< wall time the saved solve had taken
  };

  /// Off: saves and finds nothing. On: `dir`/checkpoint; with `resume`, reads what is there
  /// (n_flow values in the steady state), after checking the problem is `identity`.
  PointCheckpoint() = default;
  PointCheckpoint(const std::string& dir, nlohmann::json identity, bool resume, std::size_t n_flow);

  bool on() const { return !dir_.empty(); }
  const Steady& steady() const { return steady_; }
  /// Hands over the saved steady flow (read on resume), leaving none in this object.
  std::vector<double> take_steady_flow() { return std::move(steady_.wf); }
  /// Saves the steady flow (the state file first, then the head naming it).
  void save_steady(const std::vector<double>& wf, bool converged, int order, double cfl, double residual0,
                   double elapsed_s);
  /// The p-k start's flow solves, kept in this checkpoint (the object must outlive the store).
  coupling::TransferStore transfer_store();
  int transfers() const { return static_cast<int>(transfer_.size()); }
  /// Frequencies the store has handed back instead of a flow solve.
  int transfers_reused() const { return reused_; }

  /// The eigen start's result (its guess but the state, which is the steady flow's, and its
  /// `start` entry of hopf.json), once it is done: a resume then goes straight to the Hopf solve.
  void save_start(const stability::HopfGuess& g, const nlohmann::json& info);
  bool has_start() const { return start_size_ > 0; }
  /// Hands over the saved start on the state w0; `info` gets its hopf.json entry.
  stability::HopfGuess take_start(std::vector<double> w0, nlohmann::json& info);

 private:
  void write_head() const;
  /// The checkpoint's entries, checked (`path` names point.json in the messages).
  void read_steady(const nlohmann::json& s, const std::string& path, std::size_t n_flow);
  void read_start(const nlohmann::json& st, const std::string& path, std::size_t n_flow);
  void read_transfer(const nlohmann::json& t, const std::string& path);
  std::string dir_;
  nlohmann::json identity_;
  Steady steady_;
  std::map<double, Eigen::MatrixXcd> transfer_;
  int reused_ = 0;
  stability::HopfGuess start_;  ///< read on resume (w unused); no vectors once saved or taken
  std::size_t start_size_ = 0;  ///< the start's unknowns (0: no start)
  nlohmann::json start_info_;
};

/// The rigid steady flow of `sys` and its coupled rest state, as steady_equilibrium solves it, kept
/// in `ck`: the iterate every `interval_s` seconds (0: every step) and the converged state. Resumed from `ck` when it
/// holds either (a converged one is used as it is). `before_s` gets the wall time earlier runs spent on the solve (0
/// when nothing was resumed).
std::vector<double> checkpointed_steady(const coupling::AeroelasticSystem& sys, const flow::SteadyOptions& sopts,
                                        PointCheckpoint& ck, double interval_s, double& before_s);

}  // namespace aerohopf::flutter
