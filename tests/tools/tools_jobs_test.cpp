// The job layer: every job runs once, finished() is serialised, the first failure stops
// the rest and comes back to the caller, and abandoned jobs are not reported finished.

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/jobs/jobs.hpp"

using namespace syncseg::tools;

TEST_CASE("every job runs once and is reported finished once, on any number of threads") {
  for (const std::int64_t threads : {1, 2, 7}) {
    INFO("threads " << threads);
    ThreadJobs jobs({.threads = threads});
    constexpr std::size_t kJobs = 200;
    std::vector<std::atomic<int>> ran(kJobs);
    std::vector<int> finished_count(kJobs, 0);  // written only in finished(): serialised
    int inside = 0, most_inside = 0;            // finished() never overlaps itself
    jobs.run(
        kJobs,
        [&](std::size_t i, const JobContext&) {
          ++ran[i];
          return true;
        },
        [&](std::size_t i) {
          most_inside = std::max(most_inside, ++inside);
          ++finished_count[i];
          --inside;
        });
    for (std::size_t i = 0; i < kJobs; ++i) {
      CHECK(ran[i] == 1);
      CHECK(finished_count[i] == 1);
    }
    CHECK(most_inside == 1);
    CHECK(jobs.parallelism() == std::size_t(threads));
  }
}

TEST_CASE("no more threads than jobs, and none at all for no job") {
  ThreadJobs jobs({.threads = 8});
  jobs.run(3, [](std::size_t, const JobContext&) { return true; }, [](std::size_t) {});
  CHECK(jobs.parallelism() == 3);
  int calls = 0;
  jobs.run(0, [&](std::size_t, const JobContext&) { return ++calls, true; }, [](std::size_t) {});
  CHECK(calls == 0);
}

TEST_CASE("the first failure stops the other jobs and is rethrown, and abandoned jobs are not finished") {
  ThreadJobs jobs({.threads = 2});
  std::atomic<int> started{0}, abandoned{0};
  std::set<std::size_t> finished;
  const auto job = [&](std::size_t i, const JobContext& context) {
    ++started;
    if (i < 3) return true;
    if (i == 3) {
      // Fail only once the other thread is inside a later job, which must then be abandoned.
      for (int k = 0; k < 2000 && started.load() < 5; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      throw RunError("job 3 failed");
    }
    // The later ones run until told to stop (or give up after 2 s, which fails the test).
    for (int k = 0; k < 2000 && !context.stop.load(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (context.stop.load()) {
      ++abandoned;
      return false;
    }
    return true;
  };
  CHECK_THROWS_WITH(jobs.run(100, job, [&](std::size_t i) { finished.insert(i); }), "job 3 failed");
  CHECK(started < 100);  // no new job after the failure
  CHECK(abandoned >= 1);
  CHECK(finished == std::set<std::size_t>{0, 1, 2});
}

TEST_CASE("a failure in finished() is the run's failure too") {
  ThreadJobs jobs({.threads = 1});
  CHECK_THROWS_WITH(jobs.run(5, [](std::size_t, const JobContext&) { return true; },
                             [](std::size_t i) {
                               if (i == 2) throw RunError("cannot write the checkpoint");
                             }),
                    "cannot write the checkpoint");
}

TEST_CASE("the thread count is checked, naming the flag") {
  CHECK_THROWS_WITH((ThreadJobsOptions{.threads = -1}.validate()),
                    "--jobs: -1 is out of range: allowed 0 (every core) to 256");
  CHECK_THROWS_WITH((ThreadJobsOptions{.threads = 257, .flag = "--threads"}.validate()),
                    "--threads: 257 is out of range: allowed 0 (every core) to 256");
  CHECK_NOTHROW(ThreadJobsOptions{.threads = 0}.validate());
}

TEST_CASE("an interrupt from outside stops handing out jobs, the jobs under way see it, and run() returns") {
  std::atomic<int> interrupt{0};
  ThreadJobs jobs({.threads = 2, .interrupt = &interrupt});
  constexpr std::size_t kJobs = 100;
  std::atomic<std::size_t> started{0};
  std::vector<int> finished_count(kJobs, 0);
  jobs.run(
      kJobs,
      [&](std::size_t i, const JobContext& context) {
        ++started;
        if (i == 10) interrupt = 15;  // as a signal handler would, from nowhere in particular
        return !context.stopping();   // a long job abandons when it sees it
      },
      [&](std::size_t i) { ++finished_count[i]; });
  // Each of the two threads may have taken one more job before it looked again.
  CHECK(started <= 13);
  int finished = 0;
  for (const int n : finished_count) finished += n;
  CHECK(finished < int(started));
}
