#pragma once
// Progress of a long run on stderr, with an ETA. On a terminal one line is redrawn in
// place (\r); otherwise (a log file, CI) a plain line is printed every 10 % or 10 s.
// Nothing is shown for runs that finish within the first second, or when quiet.

#include <chrono>
#include <cstdio>
#include <string>

namespace syncseg::tools {

struct ProgressOptions {
  bool quiet = false;
  /// Nothing is printed before this much time has passed (short runs stay silent).
  double delay_seconds = 1.0;
  /// Plain (non-terminal) mode: a line at least every this many seconds ...
  double plain_interval_seconds = 10.0;
  /// ... or every this fraction of the work.
  double plain_step = 0.1;
  /// Terminal mode: redraw at most this often.
  double redraw_interval_seconds = 0.1;
};

/// "bounce: 45.2% (3616/8000 bead-periods), 12 s elapsed, ETA 15 s"
std::string format_progress(const std::string& label, double done, double total, const std::string& unit,
                            double elapsed_seconds);

class Progress {
 public:
  /// `total` units of work named `unit` ("bead-periods"); output goes to `stream`
  /// (stderr by default), redrawn in place when it is a terminal.
  Progress(std::string label, double total, std::string unit, ProgressOptions options = {},
           std::FILE* stream = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` units finished so far (cheap to call often: it looks at the clock only).
  void update(double done);
  /// Clear the redrawn line (terminal) or print the final line (plain, if any was shown).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  double seconds_since(Clock::time_point t) const;
  void print(double done);

  std::string label_, unit_;
  double total_;
  ProgressOptions options_;
  std::FILE* stream_;
  bool terminal_;
  Clock::time_point start_, last_print_;
  double last_fraction_ = 0.0;
  bool shown_ = false, finished_ = false;
  double done_ = 0.0, last_done_ = -1.0;
};

}  // namespace syncseg::tools
