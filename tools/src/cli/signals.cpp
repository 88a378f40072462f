#include "syncseg/tools/cli/signals.hpp"

#include <signal.h>

#include <stdexcept>

#include <fmt/format.h>

namespace syncseg::tools {
namespace {

// A lock-free atomic is what a signal handler may touch (besides volatile sig_atomic_t).
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<int> g_received{0};
std::atomic<bool> g_installed{false};

constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP};
struct sigaction g_previous[sizeof kStopSignals / sizeof kStopSignals[0]];

extern "C" void record_stop_signal(int signal) {
  int none = 0;
  if (g_received.compare_exchange_strong(none, signal)) return;
  // The second signal: the user (or the scheduler) insists. The default action, now: the
  // signal is blocked while this handler runs, so it is delivered as soon as it returns.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal, &default_action, nullptr);
  ::raise(signal);
}

}  // namespace

StopSignals::StopSignals() {
  if (g_installed.exchange(true)) throw std::logic_error("StopSignals installed twice");
  g_received = 0;
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // system calls under way go on (file writes, waitpid)
  for (std::size_t k = 0; k < std::size(kStopSignals); ++k) ::sigaction(kStopSignals[k], &action, &g_previous[k]);
}

StopSignals::~StopSignals() {
  for (std::size_t k = 0; k < std::size(kStopSignals); ++k) ::sigaction(kStopSignals[k], &g_previous[k], nullptr);
  g_installed = false;
}

int stop_signal() noexcept { return g_received.load(std::memory_order_relaxed); }

const std::atomic<int>& stop_signal_flag() noexcept { return g_received; }

std::string signal_name(int signal) {
  switch (signal) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return fmt::format("signal {}", signal);
  }
}

}  // namespace syncseg::tools
