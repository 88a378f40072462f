#include "syncseg/tools/cli/progress.hpp"

#include <unistd.h>

#include <algorithm>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {

std::string format_progress(const std::string& label, double done, double total, const std::string& unit,
                            double elapsed_seconds) {
  const double fraction = total > 0.0 ? std::clamp(done / total, 0.0, 1.0) : 1.0;
  std::string eta = "?";
  if (fraction > 0.0) eta = format_duration(elapsed_seconds * (1.0 - fraction) / fraction);
  return fmt::format("{}: {:.1f}% ({:.0f}/{:.0f} {}), {} elapsed, ETA {}", label, 100.0 * fraction, done, total,
                     unit, format_duration(elapsed_seconds), eta);
}

Progress::Progress(std::string label, double total, std::string unit, ProgressOptions options, std::FILE* stream)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      options_(options),
      stream_(stream),
      terminal_(stream != nullptr && ::isatty(::fileno(stream)) == 1),
      start_(Clock::now()),
      last_print_(start_) {}

Progress::~Progress() { finish(); }

double Progress::seconds_since(Clock::time_point t) const {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void Progress::update(double done) {
  done_ = done;
  if (options_.quiet || finished_ || !stream_) return;
  const double elapsed = seconds_since(start_);
  if (elapsed < options_.delay_seconds) return;
  const double since_last = seconds_since(last_print_);
  const double fraction = total_ > 0.0 ? done / total_ : 1.0;
  const bool due = terminal_ ? (!shown_ || since_last >= options_.redraw_interval_seconds)
                             : (!shown_ || since_last >= options_.plain_interval_seconds ||
                                fraction - last_fraction_ >= options_.plain_step);
  if (due) print(done);
}

void Progress::print(double done) {
  const std::string line = format_progress(label_, done, total_, unit_, seconds_since(start_));
  if (terminal_)
    std::fprintf(stream_, "\r%s\033[K", line.c_str());  // \033[K: erase what a longer line left
  else
    std::fprintf(stream_, "%s\n", line.c_str());
  std::fflush(stream_);
  shown_ = true;
  last_print_ = Clock::now();
  last_fraction_ = total_ > 0.0 ? done / total_ : 1.0;
  last_done_ = done;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (options_.quiet || !shown_ || !stream_) return;
  if (terminal_) {
    std::fprintf(stream_, "\r\033[K");
    std::fflush(stream_);
  } else if (done_ > last_done_) {
    print(done_);  // the last state, unless the last line already showed it
  }
}

}  // namespace syncseg::tools
