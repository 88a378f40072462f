#include "syncseg/tools/jobs/distributed.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"

#ifdef SYNCSEG_HAVE_MPI
#include <mpi.h>
#endif

namespace syncseg::tools {

std::vector<std::size_t> longest_first(const std::vector<double>& costs) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  return order;
}

ShardOptions ShardOptions::parse(const std::string& text, const std::string& flag) {
  ShardOptions s;
  s.flag = flag;
  const auto slash = text.find('/');
  const auto number = [&](const std::string& part) -> std::int64_t {
    if (part.empty() || part.size() > 12 || part.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("{}: '{}' is not of the form k/n with whole numbers 1 <= k <= n <= {}", flag, text,
                                   kMaxShards));
    return std::stoll(part);
  };
  if (slash == std::string::npos)
    throw InputError(
        fmt::format("{}: '{}' is not of the form k/n with whole numbers 1 <= k <= n <= {}", flag, text, kMaxShards));
  s.index = number(text.substr(0, slash));
  s.count = number(text.substr(slash + 1));
  s.validate();
  return s;
}

void ShardOptions::validate() const {
  if (count < 1 || count > kMaxShards || index < 1 || index > count)
    throw InputError(fmt::format("{}: {}/{} is out of range: allowed k/n with 1 <= k <= n <= {}", flag, index, count,
                                 kMaxShards));
}

std::vector<std::size_t> ShardOptions::select(const std::vector<double>& costs) const {
  const std::vector<std::size_t> order = longest_first(costs);
  std::vector<std::size_t> mine;
  for (std::size_t p = std::size_t(index - 1); p < order.size(); p += std::size_t(count)) mine.push_back(order[p]);
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::string ShardOptions::name() const { return fmt::format("shard-{}-of-{}", index, count); }

int launched_ranks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) return 1;
  const int n = std::atoi(size);
  return n > 1 ? n : 1;
}

namespace {
// Tags of the messages between rank 0 and a worker: a worker asks (ready, result,
// abandoned, failed), rank 0 answers each with a task or stop.
enum Tag : int { kReady = 1, kResult, kAbandoned, kFailed, kTask, kStop };
// Between polls of an idle rank (Open MPI's blocking calls spin a core; a poll with a
// sleep leaves it to the workers, at this much delay per message).
constexpr auto kPollPause = std::chrono::milliseconds(1);
}  // namespace

#ifdef SYNCSEG_HAVE_MPI
namespace {

void send(int to, int tag, const std::string& bytes) {
  if (bytes.size() > std::size_t(INT_MAX)) throw RunError("MPI: a message over 2 GiB");
  MPI_Send(bytes.data(), int(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

struct Message {
  int source = 0, tag = 0;
  std::string bytes;
};

// The next message from `source` (MPI_ANY_SOURCE: anyone), polled with a pause; `arrived`
// (if given) is set when the poll saw it.
Message receive(int source, std::chrono::steady_clock::time_point* arrived = nullptr) {
  MPI_Status status;
  int flag = 0;
  for (;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(kPollPause);
  }
  if (arrived) *arrived = std::chrono::steady_clock::now();
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(std::size_t(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

}  // namespace
#endif

MpiWorld* MpiWorld::get() {
  static std::unique_ptr<MpiWorld> world;
  static std::once_flag once;
  std::call_once(once, [] {
    const int ranks = launched_ranks();
    if (ranks <= 1) return;
#ifdef SYNCSEG_HAVE_MPI
    // Only the main thread calls MPI (a rank's runs may use threads).
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    world.reset(new MpiWorld(rank, size));
#else
    throw InputError(fmt::format("started by mpirun with {} ranks, but this syncseg was built without MPI "
                                 "(SYNCSEG_MPI=OFF): run it without mpirun, or split the sweep with --shard k/n",
                                 ranks));
#endif
  });
  return world.get();
}

MpiWorld::~MpiWorld() {
#ifdef SYNCSEG_HAVE_MPI
  try {
    if (!released_) {
      // Ended before the exchange (e.g. a bad input, refused before any run): release the
      // other side, which would otherwise wait for ever.
      if (coordinator()) {
        for (int w = 1; w < size_; ++w) send(w, kStop, "");
      } else {
        send(0, kFailed, fmt::format("ended before taking a run (see its stderr)"));
        receive(0);
      }
    }
  } catch (...) {
  }
  MPI_Finalize();
#endif
}

std::size_t MpiWorld::coordinate(const std::vector<std::string>& tasks, const std::vector<double>& costs,
                                 const std::function<void(std::size_t, const std::string&)>& finished,
                                 const std::atomic<int>* interrupt) {
  messages_ = bytes_ = 0;
  busy_seconds_ = 0.0;
  std::size_t done = 0;
#ifdef SYNCSEG_HAVE_MPI
  const std::vector<std::size_t> order = longest_first(costs);
  std::size_t next = 0;
  constexpr std::size_t kNone = SIZE_MAX;
  std::vector<std::size_t> holding(std::size_t(size_), kNone);
  std::exception_ptr failure;
  int active = size_ - 1;  // workers not yet told to stop
  while (active > 0) {
    std::chrono::steady_clock::time_point arrived;
    Message m = receive(MPI_ANY_SOURCE, &arrived);
    ++messages_;
    bytes_ += m.bytes.size();
    const std::size_t held = holding[std::size_t(m.source)];
    holding[std::size_t(m.source)] = kNone;
    bool stop_worker = false;
    if (m.tag == kResult && held != kNone) {
      try {
        finished(held, m.bytes);
        ++done;
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
    } else if (m.tag == kAbandoned) {
      stop_worker = true;  // interrupted there: its next task would be abandoned too
    } else if (m.tag == kFailed) {
      if (!failure)
        failure = std::make_exception_ptr(RunError(fmt::format("MPI rank {}: {}", m.source, m.bytes)));
      stop_worker = true;
    }
    const bool interrupted = interrupt && interrupt->load() != 0;
    if (stop_worker || failure || interrupted || next >= order.size()) {
      send(m.source, kStop, "");
      --active;
    } else {
      holding[std::size_t(m.source)] = order[next];
      send(m.source, kTask, tasks[order[next++]]);
    }
    busy_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - arrived).count();
  }
  released_ = true;
  if (failure) std::rethrow_exception(failure);
#else
  (void)tasks, (void)costs, (void)finished, (void)interrupt;
#endif
  return done;
}

void MpiWorld::serve(const std::function<std::optional<std::string>(const std::string&, const JobContext&)>& work,
                     const std::atomic<int>* interrupt) {
#ifdef SYNCSEG_HAVE_MPI
  std::atomic<bool> stop{false};
  std::mutex shared;
  const JobContext context{stop, shared, interrupt};
  send(0, kReady, "");
  for (;;) {
    const Message m = receive(0);
    if (m.tag == kStop) break;
    std::optional<std::string> result;
    try {
      result = work(m.bytes, context);
    } catch (const std::exception& e) {
      send(0, kFailed, e.what());
      receive(0);  // the stop
      break;
    }
    if (result) send(0, kResult, *result);
    else send(0, kAbandoned, "");
  }
  released_ = true;
#else
  (void)work, (void)interrupt;
#endif
}

}  // namespace syncseg::tools
