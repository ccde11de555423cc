// run.log (run_log.hpp): a file sink added to the default logger for the run, the logger's level
// lowered to info for it while the terminal's sinks keep the level the terminal had.
#include "run_log.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/basic_file_sink.h>

#include <algorithm>

namespace cspm {

RunLog::RunLog(const std::string& path, bool append)
    : logger_(spdlog::default_logger()),
      level_(logger_->level()),
      flush_level_(logger_->flush_level()) {
  // Truncated: a run folder used again holds this run's log only, as its frames are this run's
  // (a restart continues the log of the run it continues).
  sink_ = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, !append);
  sink_->set_level(spdlog::level::info);
  sink_->set_formatter(std::make_unique<spdlog::pattern_formatter>("%Y-%m-%dT%H:%M:%S.%eZ %l %v",
                                                                   spdlog::pattern_time_type::utc));
  for (auto& s : logger_->sinks()) {
    sink_levels_.emplace_back(s, s->level());
    s->set_level(std::max(s->level(), level_));  // the terminal keeps its level
  }
  logger_->sinks().push_back(sink_);
  logger_->set_level(std::min(level_, spdlog::level::info));
  // Every line at once (a run logs a few dozen): a killed run leaves all it had logged.
  logger_->flush_on(spdlog::level::info);
  file_only_ = std::make_shared<spdlog::logger>("cspm.run_log", sink_);
  file_only_->set_level(spdlog::level::info);
  file_only_->flush_on(spdlog::level::info);
}

RunLog::~RunLog() {
  sink_->flush();
  auto& sinks = logger_->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
  for (auto& [s, level] : sink_levels_) s->set_level(level);
  logger_->set_level(level_);
  logger_->flush_on(flush_level_);
}

void RunLog::note(const std::string& line) {
  file_only_->info(line);
}

std::string command_text(const std::vector<std::string>& command) {
  std::string out;
  for (const auto& a : command) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                         "OPQRSTUVWXYZ0123456789_./=,:+-@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace cspm
