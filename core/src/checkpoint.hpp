// A run's checkpoint file (docs/user/outputs.md, "checkpoint.cspm"): a header (cspm version, deck,
// the hash of its resolved values, step and time) and the state, written atomically, checked on
// load.
#pragma once

#include <cspm/state.hpp>
#include <string>
#include <vector>

namespace cspm {

/// The name of a run folder's checkpoint (the newest complete one; each replaces the last).
inline constexpr const char* kCheckpointFile = "checkpoint.cspm";

/// What a checkpoint says of itself, before the state.
struct CheckpointHeader {
  std::string version;   // CSPM_VERSION of the run that wrote it
  std::string deck;      // the deck's path, as the run was given it
  std::string resolved;  // the deck's resolved values (summary.json's run.deck), JSON text
  std::string deck_hash;
  long dimension = 0;
  long step = 0;
  double t = 0;
  std::vector<std::string> sets;  // the deck's --set overrides, in order
  /// To or from the archive's first records.
  void state(StateArchive& a);
};

/// The hash of a deck's resolved values (FNV-1a, 16 hex digits) without the [output] checkpoint
/// keys: those may change on a restart.
std::string deck_hash(const std::string& resolved);

/// Writes DIR/checkpoint.cspm from `state` (its header records first): temp file, fsync, rename,
/// the folder fsynced. Throws OutputError naming the file.
void write_checkpoint(const std::string& dir, const StateArchive& state);

/// Reads DIR/checkpoint.cspm, checks its size, checksum and format, and reads its header into h:
/// the archive is then at the state. Throws InputError naming the file and what is wrong.
StateArchive read_checkpoint(const std::string& dir, CheckpointHeader& h);

/// Checks that a checkpoint fits the run that loads it: the same cspm version, dimension and
/// deck hash (a mismatch names the first key whose value differs). Throws InputError.
void check_checkpoint(const StateArchive& a, const CheckpointHeader& h, const std::string& resolved,
                      long dimension);

}  // namespace cspm
