#include "aerohopf/core/interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include <fmt/format.h>

namespace aerohopf {

namespace {

// Fixed storage, so that the handler touches only lock-free atomics and calls only
// async-signal-safe functions (unlink, signal, raise).
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
std::atomic<int> slot_state[kSlots];  // 0 free, 1 being filled, 2 holds a path
char slot_path[kSlots][kPathMax];

std::atomic<int> graceful_depth{0};
std::atomic<int> pending_signal{0};
std::atomic<bool> installed{false};

void remove_temporaries() {
  for (int i = 0; i < kSlots; ++i)
    if (slot_state[i].load() == 2) ::unlink(slot_path[i]);
}

extern "C" void on_stop_signal(int sig) {
  if (graceful_depth.load() > 0 && pending_signal.load() == 0) {
    pending_signal.store(sig);
    return;
  }
  remove_temporaries();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void install_signal_handlers() {
  if (installed.exchange(true)) return;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM}) sigaction(sig, &sa, nullptr);
}

int stop_signal() { return pending_signal.load(); }

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", sig);
}

GracefulStop::GracefulStop() { graceful_depth.fetch_add(1); }
GracefulStop::~GracefulStop() { graceful_depth.fetch_sub(1); }

TemporaryFileGuard::TemporaryFileGuard(const std::string& path) {
  if (path.size() >= kPathMax) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slot_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(slot_path[i], path.c_str(), path.size() + 1);
      slot_state[i].store(2);
      slot_ = i;
      return;
    }
  }
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ >= 0) slot_state[slot_].store(0);
}

}  // namespace aerohopf
