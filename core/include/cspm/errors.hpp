// Error types of cspm and the process exit codes they map to.
// InputError: bad deck, option or plugin; an unstable run is a result (RunResult), not an error.
#pragma once

#include <stdexcept>
#include <string>

namespace cspm {

enum ExitCode : int {
  kExitCompleted = 0,
  kExitInternal = 1,     // bug or environment failure (I/O, out of memory)
  kExitBadInput = 2,     // deck, command line, plugin library
  kExitUnstable = 3,     // run stopped by the stability monitor
  kExitInterrupted = 4,  // SIGINT or SIGTERM: the run ended early, its summary says so
  kExitOutput = 5,       // an output file could not be written (disk full, no permission)
  kExitMaxSteps = 6,     // [simulation] max_steps reached before t_end
};

/// Bad input: the message names the file, the key (and line) and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The numbers broke down inside a step (e.g. a non-finite position reached the neighbour
/// search): the time loop treats it as an instability, not as an internal error.
class NumericalBreakdown : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file could not be written (or did not read back): names the file and the cause.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Raised when a plugin library cannot be used (missing, wrong ABI, ...). Also bad input.
class PluginError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace cspm
