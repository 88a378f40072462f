#pragma once
// Running many independent jobs (the runs of a sweep) and collecting what they give back.
// A sweep (phase-diagram) describes its jobs and merges their results; a JobRunner decides
// where they run: ThreadJobs on the threads of this process. The MPI ranks and shards of a
// cluster are in jobs/distributed.hpp: there a job runs in another process, so it goes out
// and comes back as bytes.
//
// The contract every runner keeps:
// - job(i, stop) runs each index in [0, count) at most once, on any thread; it must be
//   free of shared state but for what it reaches through JobLock.
// - finished(i) is called after job i returned, serialised with every other finished()
//   and every JobLock, in completion order (which varies between runs: results must not
//   depend on it).
// - The first exception (from a job or from finished) stops handing out jobs and raises
//   `stop`, which long jobs poll to abandon early; it is rethrown once every thread has
//   ended. A job that sees `stop` returns without a result: finished is not called for it.
// - An interrupt from outside (a signal, ThreadJobsOptions::interrupt) stops handing out
//   jobs too, and JobContext::stopping() says so to the jobs under way; run() then returns
//   normally once they have ended, and the caller tells from its results what was not done.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace syncseg::tools {

/// The lock serialising finished() and whatever jobs share (a progress line, say).
using JobLock = std::lock_guard<std::mutex>;

struct JobContext {
  const std::atomic<bool>& stop;  ///< raised when another job failed: abandon and return
  std::mutex& shared;             ///< held by finished(); take it (JobLock) for shared state
  const std::atomic<int>* interrupt = nullptr;  ///< non-zero: stop from outside (a signal)
  /// What a long job polls: another job failed, or the run is interrupted.
  bool stopping() const noexcept {
    return stop.load(std::memory_order_relaxed) || (interrupt && interrupt->load(std::memory_order_relaxed) != 0);
  }
};

/// Runs job(i, context) for i in [0, count); returns normally (all done) or rethrows the
/// first failure. `job` returns true when it finished (then finished(i) is called), false
/// when it abandoned on `stop`.
class JobRunner {
 public:
  virtual ~JobRunner() = default;
  virtual void run(std::size_t count, const std::function<bool(std::size_t, const JobContext&)>& job,
                   const std::function<void(std::size_t)>& finished) = 0;
  /// How many jobs ran at once in the last run() (for the summary line).
  virtual std::size_t parallelism() const noexcept = 0;
};

struct ThreadJobsOptions {
  /// Threads at most (0: one per core); never more than there are jobs.
  std::int64_t threads = 0;
  std::string flag = "--jobs";  ///< the flag that set `threads`, for messages
  /// Non-zero when set from outside (e.g. cli/signals.hpp's stop_signal_flag()): no job is
  /// started after that, and the jobs under way see JobContext::stopping(). Null: none.
  const std::atomic<int>* interrupt = nullptr;
  static constexpr std::int64_t kMaxThreads = 256;
  /// Throws InputError naming `flag` unless 0 <= threads <= kMaxThreads.
  void validate() const;
};

/// The jobs on this process's threads (the calling thread is one of them). Threads the
/// system refuses to start are done without, with a note on stderr.
class ThreadJobs final : public JobRunner {
 public:
  explicit ThreadJobs(ThreadJobsOptions options) : options_(options) {}
  void run(std::size_t count, const std::function<bool(std::size_t, const JobContext&)>& job,
           const std::function<void(std::size_t)>& finished) override;
  std::size_t parallelism() const noexcept override { return used_; }

 private:
  ThreadJobsOptions options_;
  std::size_t used_ = 1;
};

}  // namespace syncseg::tools
