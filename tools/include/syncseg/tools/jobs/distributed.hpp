#pragma once
// A sweep's runs beyond one process: MPI ranks under mpirun, and shards for a batch
// scheduler's job array. Generic: a task and its result are opaque bytes (the sweep packs
// them); what the runners share is the order, longest expected first, so that the last
// runs to finish are short ones.
//
// MPI (built with SYNCSEG_MPI, and only under mpirun with more than one rank): rank 0 only
// coordinates (hands a task to each worker that asks, collects the result, writes), ranks
// 1.. only work, one task at a time. Rank 0 mostly sleeps in a poll (1 ms between probes),
// so `mpirun -n N` gives N - 1 workers and N ranks on N cores lose little.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "syncseg/tools/jobs/jobs.hpp"

namespace syncseg::tools {

/// The tasks' indices by expected cost, largest first; equal costs by index (deterministic).
std::vector<std::size_t> longest_first(const std::vector<double>& costs);

/// `--shard k/n`: share k (1-based) of n.
struct ShardOptions {
  std::int64_t index = 1, count = 1;
  std::string flag = "--shard";
  static constexpr std::int64_t kMaxShards = 100000;
  /// Reads "k/n"; throws InputError naming `flag` unless 1 <= k <= n <= kMaxShards.
  static ShardOptions parse(const std::string& text, const std::string& flag = "--shard");
  void validate() const;
  /// Of tasks with these costs, this shard's (sorted indices): position p of longest_first
  /// goes to shard p mod n + 1, so that every shard gets long and short runs alike.
  std::vector<std::size_t> select(const std::vector<double>& costs) const;
  /// "shard-k-of-n": the folder (under the output dir) of this shard's file.
  std::string name() const;
};

/// This process's place under mpirun; empty when not under mpirun with more than one rank,
/// or when built without MPI (then mpirun starts N independent copies: refused, see
/// launched_by_mpirun).
class MpiWorld {
 public:
  /// Initialises MPI (once) when under mpirun with more than one rank; null otherwise.
  static MpiWorld* get();
  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  bool coordinator() const noexcept { return rank_ == 0; }

  /// Rank 0: hands out tasks[i] (bytes) in longest_first(costs) order to the workers and
  /// calls finished(i, result bytes) as results come (serialised, on this thread; the
  /// results of runs under way are still collected after an interrupt). Stops handing out
  /// on the first failure (rethrown, as RunError naming the rank, once every worker is
  /// idle) or when *interrupt becomes non-zero. Returns the count of tasks finished.
  std::size_t coordinate(const std::vector<std::string>& tasks, const std::vector<double>& costs,
                         const std::function<void(std::size_t, const std::string&)>& finished,
                         const std::atomic<int>* interrupt);
  /// Ranks 1..: runs work(task bytes, context) for each task rank 0 hands out until told to
  /// stop; a result (bytes) goes back to rank 0, nullopt means abandoned (context.stopping()).
  /// An exception from work is sent to rank 0 (its message) and ends serving.
  void serve(const std::function<std::optional<std::string>(const std::string&, const JobContext&)>& work,
             const std::atomic<int>* interrupt);

  /// The coordinator's traffic in the last coordinate(): messages and bytes received, and
  /// the time spent on them (receiving, finished(), the reply; not the idle polls).
  std::uint64_t messages_received() const noexcept { return messages_; }
  std::uint64_t bytes_received() const noexcept { return bytes_; }
  double busy_seconds() const noexcept { return busy_seconds_; }

  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

 private:
  MpiWorld(int rank, int size) : rank_(rank), size_(size) {}
  int rank_ = 0, size_ = 1;
  bool released_ = false;  ///< the other side was told to stop (or stopped us)
  std::uint64_t messages_ = 0, bytes_ = 0;
  double busy_seconds_ = 0.0;
};

/// Ranks in this job when started by Open MPI's mpirun (OMPI_COMM_WORLD_SIZE), else 1.
int launched_ranks();

}  // namespace syncseg::tools
