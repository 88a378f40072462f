#pragma once
// Stopping a long run on SIGTERM, SIGINT or SIGHUP (a batch scheduler's time limit, Ctrl-C,
// a closed terminal) at a point where it can write a checkpoint, instead of at once. The
// handler only records the signal (async-signal-safe); the runs poll stop_signal() at their
// event or chunk boundaries, write their checkpoint and throw InterruptedError (exit 75).
// A second signal restores the default disposition and re-raises it: the process ends at
// once.

#include <atomic>
#include <string>

namespace syncseg::tools {

/// While alive, SIGTERM, SIGINT and SIGHUP are recorded rather than fatal (the first one;
/// a second ends the process). The dispositions before are restored at destruction. One
/// at a time (a second while one is alive is a logic error).
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

/// The signal recorded since the StopSignals in force was installed, or 0. Polled by runs.
int stop_signal() noexcept;
/// The flag stop_signal() reads, for code that polls an atomic (jobs/: JobContext).
const std::atomic<int>& stop_signal_flag() noexcept;

/// "SIGTERM", "SIGINT", "SIGHUP" (else "signal <n>").
std::string signal_name(int signal);

}  // namespace syncseg::tools
