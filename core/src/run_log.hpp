// run.log: the run's log in its output folder, at info level whatever the terminal's level,
// flushed line by line so that a killed run still leaves what it had logged.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cspm {

/// While alive, what the default logger logs at info level or above also goes to `path`
/// (truncated first), time-stamped in UTC; the terminal shows what it showed before.
class RunLog {
 public:
  /// append: continue the file (a restarted run), else start it empty.
  explicit RunLog(const std::string& path, bool append = false);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// A line for run.log alone: what the terminal has otherwise (the command, the final status).
  void note(const std::string& line);

 private:
  std::shared_ptr<spdlog::logger> logger_;         // the default logger the sink is added to
  std::shared_ptr<spdlog::sinks::sink> sink_;      // run.log
  std::shared_ptr<spdlog::logger> file_only_;      // note(): run.log alone
  spdlog::level::level_enum level_, flush_level_;  // the logger's, restored at the end
  std::vector<std::pair<std::shared_ptr<spdlog::sinks::sink>, spdlog::level::level_enum>>
      sink_levels_;  // the terminal's sinks', restored at the end
};

/// The command line as one line a shell reads back (arguments with spaces or quotes quoted).
std::string command_text(const std::vector<std::string>& command);

}  // namespace cspm
