// The command line of cspm: one option set per subcommand (run, check, bench, study, plugins).
// An option a subcommand does not take is an error naming the subcommand and its options.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace cspm::cli {

/// What the command line asked for, validated: the values every subcommand may read. Options a
/// subcommand does not take keep their defaults (parse() rejects them).
struct Values {
  std::string command;  // run, resume, check, bench, study, plugins; empty with --version
  /// DECK, the run folder of resume, STUDY.ini, or the NAME / DECK / FILE.so of plugins
  std::vector<std::string> operands;
  std::vector<std::string> sets;   // --set section.key=value
  std::string output_dir;          // -o
  std::string restart;             // run --restart DIR
  std::string log_level = "info";  // --log-level, after -q / -v
  std::string format = "text";     // plugins --format
  int threads = 0;                 // run, bench: 0 = the default count
  int repeat = 3;                  // bench
  int jobs = 1;                    // study
  int threads_per_job = 0;         // study: 0 = the study file's
  bool version = false;
  bool no_progress = false;
  bool dry_run = false;
  bool force = false;
  bool no_charts = false;
};

/// Parses the command line into `v`. Returns an exit code when the program is done: the help was
/// printed (0), or a usage error was (cspm::kExitBadInput); std::nullopt when `v.command` (or
/// `v.version`) is to be carried out.
std::optional<int> parse(int argc, const char* const* argv, Values& v);

}  // namespace cspm::cli
