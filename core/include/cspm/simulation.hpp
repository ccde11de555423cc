// Running a deck: builds the plugins the deck names, the scene, and runs the time loop of
// METHOD.md section 6 with the stability monitor, output and the postprocessors.
#pragma once

#include <cspm/deck.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cspm {

struct RunOptions {
  std::string output_dir;    // overrides [output] dir when not empty
  bool write_output = true;  // false: no files at all (benchmarks)
  bool progress = true;      // progress lines (on a terminal: one updated line)
  /// OpenMP threads; 0: OMP_NUM_THREADS if set, else one thread per 5000 particles, at most one
  /// per core (small runs lose more to thread synchronisation than they gain).
  int threads = 0;
  /// The command line that asked for the run, the program first (summary.json's run.command and
  /// run.log); empty for a run started otherwise.
  std::vector<std::string> command;
  /// A run folder to continue from its checkpoint (DIR/checkpoint.cspm): the run then writes
  /// into it (output_dir must be empty or the same), its frames and run.log continued.
  std::string restart;
};

struct RunResult {
  std::string status;  // completed | unstable | failed | interrupted | max_steps
  int exit_code = 0;   // see errors.hpp
  std::string output_dir;
  std::string message;  // why it stopped, for unstable / failed
  double t_final = 0;
  long steps = 0;
  double wall_seconds = 0;
  std::map<std::string, double> errors;  // the postprocessors' errors against an exact solution
  long particles = 0;
  long rate_evaluations = 0;
  double pair_entries = 0;  // neighbour entries summed over rate evaluations
  std::map<std::string, double> phase_seconds;
};

/// Loads the plugin libraries of the default folders and of the deck's [plugins] section.
void load_plugins(const Deck& deck);
/// Validates the whole deck (plugins, parameters, scene, walls) without running; returns a
/// summary line, then one line per wall (geometry, motion, treatments). Throws InputError.
std::string check_deck(const Deck& deck);
/// The deck a run folder's checkpoint was written by, for `cspm resume DIR`: its path and the
/// --set overrides it was run with.
struct CheckpointedDeck {
  std::string path;
  std::vector<std::string> sets;
};
/// Throws InputError if DIR has no readable checkpoint.
CheckpointedDeck checkpoint_deck(const std::string& dir);
/// Runs the deck. Throws InputError for bad input; an unstable run returns status "unstable".
/// With write_output, the output folder gets run.log (the log at info level, from the moment
/// the plugins are loaded and the core's settings read) besides the files of
/// docs/user/outputs.md.
RunResult run_deck(const Deck& deck, const RunOptions& options);

}  // namespace cspm
