#pragma once
// SIGINT and SIGTERM. A command stops at once on either: the temporary files of atomic writes in
// progress are removed first, so a killed run leaves only complete results and checkpoints. A
// stage that can stop cleanly (a transient, which then writes the summary of what it ran) holds
// a GracefulStop: while it lives a signal is only recorded, and the stage polls stop_signal().
// A second signal stops at once in any case.
#include <string>

namespace aerohopf {

/// Installs the handlers (idempotent).
void install_signal_handlers();

/// The signal that asked for a stop while a GracefulStop was held (0: none).
int stop_signal();

/// "SIGINT", "SIGTERM" (or "signal N").
std::string signal_name(int sig);

/// While one lives, SIGINT/SIGTERM set stop_signal() instead of ending the process.
class GracefulStop {
 public:
  GracefulStop();
  ~GracefulStop();
  GracefulStop(const GracefulStop&) = delete;
  GracefulStop& operator=(const GracefulStop&) = delete;
};

/// A temporary file the handler removes if the process is stopped while it exists.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::string& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace aerohopf
