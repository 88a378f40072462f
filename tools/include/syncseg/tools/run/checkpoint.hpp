#pragma once
// Checkpoints of `syncseg simulate`: a binary file holding everything a run needs to go
// on as if it had never stopped (the Simulation, every observer, the run index and the
// bookkeeping of the runs already done), guarded by the scene's fingerprint and a
// checksum. Written atomically: to a temporary file in the same directory, fsync'ed, then
// renamed over the previous checkpoint (and the directory fsync'ed), so a run killed at
// any instant leaves either the old checkpoint or the new one, never a torn file.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "syncseg/edmd/serialize.hpp"
#include "syncseg/edmd/simulation.hpp"

namespace syncseg::tools {

/// The project's one serializer (edmd/serialize.hpp), with what a run record adds: the
/// final state of every bead.
class BinaryWriter : public edmd::BinaryWriter {
 public:
  using edmd::BinaryWriter::BinaryWriter;
  void put_beads(const std::vector<edmd::Simulation::BeadView>& beads);
};

class BinaryReader : public edmd::BinaryReader {
 public:
  using edmd::BinaryReader::BinaryReader;
  std::vector<edmd::Simulation::BeadView> get_beads();
};

using edmd::fnv1a;

/// Which subcommand wrote a checkpoint: the frame says so, and one subcommand refuses
/// another's checkpoint by name (their payloads differ).
/// Python: the `syncseg` Python module's Simulation.save_checkpoint (tools/python/).
enum class CheckpointKind : std::uint32_t { Simulate = 1, PhaseDiagram = 2, Python = 3 };

/// Frame `payload` (magic, version, kind, length, payload, checksum) and write it
/// atomically to `path`, creating its directory. Throws RunError.
void write_checkpoint_file(const std::filesystem::path& path, CheckpointKind kind, const std::string& payload);

/// Where two fingerprints ("key = value" lines) first differ, for a refusal to resume:
/// "run.t_end = 1 there, 2 now", "<line> there, absent now" or "<line> now, absent there".
std::string fingerprint_difference(const std::string& saved, const std::string& now);

/// Before a run that starts afresh and will write checkpoints to `path`: a note on stderr
/// when a checkpoint is there (it will be replaced; the note ends with `resume_hint`), and
/// InputError when it is another subcommand's, which is not replaced.
void note_checkpoint_replaced(const std::filesystem::path& path, CheckpointKind kind, std::string_view resume_hint);

/// Remove the temporaries of checkpoints at `path` that this process or a killed one was
/// writing (".checkpoint.bin.tmp-<pid>"); those of a process still running are its own.
void remove_checkpoint_temporaries(const std::filesystem::path& path) noexcept;

/// The payload of a checkpoint of `kind` written by write_checkpoint_file. Throws
/// InputError when the file is missing, not a checkpoint, another subcommand's, or damaged.
std::string read_checkpoint_file(const std::filesystem::path& path, CheckpointKind kind);

}  // namespace syncseg::tools
