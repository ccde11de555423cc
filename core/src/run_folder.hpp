// The output folder of one run: created, locked against a second run (DIR/.cspm.lock, flock),
// and cleared of an earlier run's summary, final state, frames and a killed run's temp files.
#pragma once

#include <cstddef>
#include <string>

namespace cspm {

class RunFolder {
 public:
  /// Creates `dir`, takes its lock (InputError if another run holds it: a folder holds one run)
  /// and removes what an earlier run left there, so nothing of it can pass for this run's.
  /// `restart`: the run continues the one whose checkpoint is there: nothing is removed until
  /// the checkpoint is checked (clear_for_restart).
  explicit RunFolder(const std::string& dir, bool restart = false);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  /// What was removed, for the log ("" if nothing).
  const std::string& cleared() const { return cleared_; }

 private:
  int fd_ = -1;  // the lock file, held (flock) until the run ends
  std::string cleared_;
};

/// What a restart removes once its checkpoint is checked: the summary and final state of the
/// run it continues, the temporaries of a killed run, and the frames (particles_NNNNN.vtu,
/// walls_NNNNN.vtu; on several ranks particles_NNNNN.pvtu and its pieces particles_NNNNN_RRRR.vtu)
/// numbered first_frame or later, which a run killed after its checkpoint wrote and the restart
/// writes again. Says what, for the log ("" if nothing).
std::string clear_for_restart(const std::string& dir, std::size_t first_frame);

}  // namespace cspm
