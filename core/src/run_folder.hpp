// The output folder of one run: created, locked against a second run (DIR/.cspm.lock, flock),
// and cleared of an earlier run's summary, final state, frames and a killed run's temp files.
#pragma once

#include <string>

namespace cspm {

class RunFolder {
 public:
  /// Creates `dir`, takes its lock (InputError if another run holds it: a folder holds one run)
  /// and removes what an earlier run left there, so nothing of it can pass for this run's.
  explicit RunFolder(const std::string& dir);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  /// What was removed, for the log ("" if nothing).
  const std::string& cleared() const { return cleared_; }

 private:
  int fd_ = -1;  // the lock file, held (flock) until the run ends
  std::string cleared_;
};

}  // namespace cspm
