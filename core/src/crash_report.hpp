// A crash during a run (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT: a bug in cspm or a plugin):
// before the process dies of it, an async-signal-safe handler says so on the terminal and writes
// a summary.json with status "crashed", so the folder never shows an earlier run's summary.
#pragma once

#include <string>

namespace cspm {

/// Installs the handlers for its lifetime (one at a time; the previous ones are restored after).
class CrashReport {
 public:
  CrashReport(const std::string& output_dir, const std::string& deck);
  ~CrashReport();
  CrashReport(const CrashReport&) = delete;
  CrashReport& operator=(const CrashReport&) = delete;

  /// The step the run is in, for the report (a plain store: cheap enough for every step).
  static void at_step(long step);
};

}  // namespace cspm
