#include "syncseg/tools/jobs/jobs.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <system_error>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"

namespace syncseg::tools {

void ThreadJobsOptions::validate() const {
  if (threads < 0 || threads > kMaxThreads)
    throw InputError(fmt::format("{}: {} is out of range: allowed 0 (every core) to {}", flag, threads, kMaxThreads));
}

void ThreadJobs::run(std::size_t count, const std::function<bool(std::size_t, const JobContext&)>& job,
                     const std::function<void(std::size_t)>& finished) {
  const std::size_t hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t wanted = options_.threads > 0 ? std::size_t(options_.threads) : hardware;
  used_ = std::max<std::size_t>(1, std::min(wanted, count));

  std::mutex shared;
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  const JobContext context{stop, shared, options_.interrupt};
  auto worker = [&] {
    while (!context.stopping()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        if (!job(i, context)) return;  // abandoned: another job failed
        const JobLock lock(shared);
        finished(i);
      } catch (...) {
        const JobLock lock(shared);
        if (!failure) failure = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  {
    std::vector<std::jthread> threads;
    for (std::size_t k = 1; k < used_; ++k) {
      try {
        threads.emplace_back(worker);
      } catch (const std::system_error& e) {  // the system refuses more threads: go on with those started
        std::cerr << fmt::format("note: {}: only {} of {} threads could be started ({})\n", options_.flag, k, used_,
                                 e.what());
        used_ = k;
        break;
      }
    }
    worker();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace syncseg::tools
