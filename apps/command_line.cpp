// cspm's command line (docs/user/command-line.md): the subcommands, their option groups
// (Boost.Program_options), their help texts and the messages of bad usage (exit code 2).
#include "command_line.hpp"

#include <omp.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cctype>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/version.hpp>
#include <iostream>
#include <limits>

namespace cspm::cli {
namespace {

namespace po = boost::program_options;

// No abbreviations: with guessing, `cspm study --threads 2` would silently mean
// --threads-per-job, and an option added later could change what an old abbreviation means.
constexpr int kStyle =
    po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
constexpr std::size_t kAny = std::numeric_limits<std::size_t>::max();
constexpr unsigned kWidth = 100;
constexpr int kThreadsPerCore = 16;

struct Command {
  std::string name;
  std::string synopsis;  // what follows `cspm NAME` in the usage
  std::string summary;   // what it does; lines after the first start with two spaces
  std::string operand;   // what an operand is, for messages
  std::size_t min_operands, max_operands;
  po::options_description own;  // its options, without the general ones
};

/// Options every subcommand takes.
po::options_description general_options(Values& v, bool& help, bool& quiet, bool& verbose) {
  po::options_description g("General options (every subcommand)", kWidth);
  g.add_options()("help,h", po::bool_switch(&help), "show this subcommand's options")(
      "log-level", po::value(&v.log_level)->value_name("L"),
      "trace, debug, info (default), warn, error, off")("quiet,q", po::bool_switch(&quiet),
                                                        "only warnings and errors")(
      "verbose,v", po::bool_switch(&verbose), "debug output");
  return g;
}

// The options shared by several subcommands, each added to the subcommand's own group so that
// its help lists them together.
void add_set(po::options_description& d, Values& v) {
  d.add_options()("set", po::value(&v.sets)->composing()->value_name("section.key=value"),
                  "override a deck value (repeatable; docs/user/decks.md)");
}

void add_threads(po::options_description& d, Values& v) {
  d.add_options()("threads", po::value(&v.threads)->value_name("N"),
                  "OpenMP threads, from the set-up on (default: OMP_NUM_THREADS, else one per "
                  "5000 particles up to the number of cores; on a shared machine also set "
                  "OMP_WAIT_POLICY=passive, see docs/performance.md); results do not depend on it");
}

std::vector<Command> commands(Values& v) {
  std::vector<Command> c;
  const auto add = [&](std::string name, std::string synopsis, std::string summary,
                       std::string operand, std::size_t lo, std::size_t hi) -> auto& {
    const std::string caption = "Options of cspm " + name;
    c.push_back({std::move(name), std::move(synopsis), std::move(summary), std::move(operand), lo,
                 hi, po::options_description(caption, kWidth)});
    return c.back().own;
  };
  {
    auto& d = add("run",
                  "DECK [--set section.key=value ...] [-o DIR | --restart DIR] [--threads N] "
                  "[--no-progress]",
                  "run a deck and write its output folder (docs/user/outputs.md)", "DECK", 1, 1);
    add_set(d, v);
    d.add_options()("output,o", po::value(&v.output_dir)->value_name("DIR"),
                    "output folder (overrides [output] dir; default <deck name>_output)")(
        "restart", po::value(&v.restart)->value_name("DIR"),
        "continue the run of folder DIR from its checkpoint (DIR/checkpoint.cspm), writing on "
        "into DIR; the deck must resolve to the same values");
    add_threads(d, v);
    d.add_options()("no-progress", po::bool_switch(&v.no_progress), "no progress lines");
  }
  {
    auto& d = add("resume", "DIR [--set ...] [--threads N] [--no-progress]",
                  "continue an interrupted or killed run from its folder's checkpoint, with\n"
                  "  the deck and the --set it was run with (cspm run DECK --restart DIR); a\n"
                  "  further --set may change the [output] checkpoint keys",
                  "run folder", 1, 1);
    add_set(d, v);
    add_threads(d, v);
    d.add_options()("no-progress", po::bool_switch(&v.no_progress), "no progress lines");
  }
  {
    auto& d =
        add("check", "DECK [--set ...]",
            "validate a deck (plugins, keys, values, scene) without running it", "DECK", 1, 1);
    add_set(d, v);
  }
  {
    auto& d = add("bench", "DECK [--repeat K] [--threads N] [--set ...]",
                  "run a deck K times without output; print the median wall time,\n"
                  "  particle-steps/s, pair interactions/s, the time share of each phase and the\n"
                  "  peak memory",
                  "DECK", 1, 1);
    add_set(d, v);
    d.add_options()("repeat", po::value(&v.repeat)->value_name("K"), "number of runs (default 3)");
    add_threads(d, v);
  }
  {
    auto& d = add("study",
                  "STUDY.ini [-j N] [--threads-per-job N] [-o DIR] [--dry-run] [--force] "
                  "[--no-charts]",
                  "run a matrix of cases (docs/user/studies.md) in parallel, skipping cached\n"
                  "  ones; write DIR/study.csv and its charts",
                  "STUDY file", 1, 1);
    d.add_options()("output,o", po::value(&v.output_dir)->value_name("DIR"),
                    "output folder (default <study name>_output)")(
        "jobs,j", po::value(&v.jobs)->value_name("N"), "cases run at once (default 1)")(
        "threads-per-job", po::value(&v.threads_per_job)->value_name("N"),
        "threads of each case (default: the study's threads_per_job, else 1)")(
        "dry-run", po::bool_switch(&v.dry_run), "list the cases (cached or to run), run nothing")(
        "force", po::bool_switch(&v.force), "rerun cached cases")(
        "no-charts", po::bool_switch(&v.no_charts), "do not call plot_study.py");
  }
  {
    auto& d = add("plugins", "[NAME | DECK | FILE.so ...] [--format F]",
                  "list the plugins by family; describe the NAMEd ones (parameters); list\n"
                  "  what a deck's [plugins] section or a plugin library adds. --format\n"
                  "  markdown writes the plugin reference (docs/reference/plugins.md)",
                  "", 0, kAny);
    d.add_options()("format", po::value(&v.format)->value_name("F"),
                    "text (default) or markdown (the plugin reference of "
                    "docs/reference/plugins.md)");
  }
  return c;
}

/// "-o/--output", "--set": the names of an option as a user types them.
std::string display_name(const po::option_description& o) {
  const std::string shortname =
      o.canonical_display_name(po::command_line_style::allow_dash_for_short);
  const std::string longname = "--" + o.long_name();
  return shortname.size() == 2 && shortname[0] == '-' ? shortname + "/" + longname : longname;
}

std::string option_list(const Command& c, const po::options_description& general) {
  std::vector<std::string> names;
  for (const auto* d : {&c.own, &general})
    for (const auto& o : d->options()) names.push_back(display_name(*o));
  return "(" + join(names) + ")";
}

std::string usage_line(const Command& c) {
  return "cspm " + c.name + " " + c.synopsis;
}

void print_usage(std::ostream& out, const std::vector<Command>& cmds) {
  out << "cspm " CSPM_VERSION
         " - stabilized Corrective Smoothed Particle Method for shock waves\n"
         "and their reflection from fixed and moving walls.\n\nUsage:\n";
  for (const auto& c : cmds) {
    std::string summary = c.summary;
    for (std::size_t p = 0; (p = summary.find('\n', p)) != std::string::npos; p += 5)
      summary.replace(p, 1, "\n    ");
    out << "  " << usage_line(c) << "\n      " << summary << "\n";
  }
  out << "  cspm --help | --version\n\n"
         "`cspm SUBCOMMAND --help` lists a subcommand's options; every subcommand also takes\n"
         "--log-level L, -q/--quiet, -v/--verbose and -h/--help. An option a subcommand does not\n"
         "take is an error.\n"
         "A deck is an INI (.ini) or XML (.xml) file: share/decks/ has examples, "
         "docs/user/decks.md\n"
         "the keys.\n"
         "Exit codes: 0 completed, 1 internal error, 2 bad input, 3 run stopped as unstable,\n"
         "4 interrupted (SIGINT, SIGTERM), 5 an output file could not be written, 6 max_steps\n"
         "reached (docs/user/command-line.md).\n"
         "Plugins are loaded from <libdir>/cspm/plugins, then CSPM_PLUGIN_PATH (':'-separated\n"
         "folders), then the deck's [plugins] paths and libraries.\n";
}

void print_help(const Command& c, const po::options_description& general) {
  std::string summary = c.summary;
  summary[0] = char(std::toupper(static_cast<unsigned char>(summary[0])));
  for (std::size_t p = 0; (p = summary.find("\n  ", p)) != std::string::npos;)
    summary.erase(p + 1, 2);
  std::cout << "Usage: " << usage_line(c) << "\n\n"
            << summary << ".\n\n"
            << c.own << "\n"
            << general << "\n";
}

int usage_error(const std::string& message) {
  std::cerr << message << "\n";
  return kExitBadInput;
}

/// The message for an option this subcommand does not take: its options, the subcommands that
/// take it, or the closest of its own (a typo).
std::string unknown_option(const std::vector<Command>& cmds, const Command& c,
                           const po::options_description& general, const std::string& option) {
  std::string msg = "cspm " + c.name + ": unknown option '" + option + "'. The options of cspm " +
                    c.name + " are: " + option_list(c, general);
  // The key find_nothrow matches: long names without their dashes, short ones with theirs.
  const std::string key =
      option.rfind("--", 0) == 0 ? option.substr(2, option.find('=') - 2) : option.substr(0, 2);
  std::vector<std::string> others;
  for (const auto& o : cmds)
    if (&o != &c && o.own.find_nothrow(key, false)) others.push_back(o.name);
  if (!others.empty()) {
    const std::string last = others.back();
    others.pop_back();
    msg += ". " + option + " is an option of " +
           (others.empty() ? last : join(others) + " and " + last);
    if (c.name == "run" && key == "dry-run")
      msg += "; to validate a deck without running it, use `cspm check DECK`";
  } else {
    std::vector<std::string> names;
    for (const auto* d : {&c.own, &general})
      for (const auto& o : d->options()) names.push_back("--" + o->long_name());
    const std::string near = closest_match(option, names);
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
  }
  return msg + " (see cspm " + c.name + " --help)";
}

}  // namespace

std::optional<int> parse(int argc, const char* const* argv, Values& v) {
  bool help = false, quiet = false, verbose = false;
  const po::options_description general = general_options(v, help, quiet, verbose);
  const std::vector<Command> cmds = commands(v);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_usage(std::cerr, cmds);
    return kExitBadInput;
  }
  if (args[0].rfind('-', 0) == 0) {
    // No subcommand: only --help and --version. The subcommands' options come after their
    // name, so that each is checked against the subcommand that takes it.
    std::string after = "SUBCOMMAND";  // the subcommand named further on, if any
    for (const auto& a : args)
      for (const auto& c : cmds)
        if (a == c.name && after == "SUBCOMMAND") after = c.name;
    for (const auto& a : args) {
      if (a == "--help" || a == "-h") {
        help = true;
      } else if (a == "--version") {
        v.version = true;
      } else {
        return usage_error("cspm: '" + a +
                           "': before a subcommand the only options are --help and --version; a "
                           "subcommand's options come after its name (cspm " +
                           after + " --help lists them)");
      }
    }
    if (help) {
      print_usage(std::cout, cmds);
      return kExitCompleted;
    }
    return std::nullopt;
  }

  const Command* cmd = nullptr;
  std::vector<std::string> names;
  for (const auto& c : cmds) {
    names.push_back(c.name);
    if (c.name == args[0]) cmd = &c;
  }
  if (!cmd) {
    std::string msg =
        "cspm: unknown command '" + args[0] + "'. Valid commands are: (" + join(names) + ")";
    const auto near = closest_match(args[0], names);
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    return usage_error(msg + " (see cspm --help)");
  }
  const Command& c = *cmd;
  v.command = c.name;

  po::options_description hidden;
  hidden.add_options()("operand", po::value(&v.operands));
  po::positional_options_description pos;
  pos.add("operand", -1);
  po::options_description all;
  all.add(c.own).add(general).add(hidden);
  po::variables_map vm;
  try {
    const po::parsed_options parsed = po::command_line_parser({args.begin() + 1, args.end()})
                                          .options(all)
                                          .positional(pos)
                                          .style(kStyle)
                                          .run();
    // The operands' hidden option is no option a user can type.
    for (const auto& o : parsed.options)
      if (o.string_key == "operand" && o.position_key < 0)
        return usage_error(unknown_option(cmds, c, general, "--operand"));
    po::store(parsed, vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    return usage_error(unknown_option(cmds, c, general, e.get_option_name()));
  } catch (const po::error& e) {
    return usage_error("cspm " + c.name + ": " + e.what() + " (see cspm " + c.name + " --help)");
  }
  if (help) {
    print_help(c, general);
    return kExitCompleted;
  }

  const std::size_t n = v.operands.size();
  if (n < c.min_operands || n > c.max_operands)
    return usage_error("cspm " + c.name + ": expected exactly one " + c.operand + ", got " +
                       std::to_string(n) + (n ? " (" + join(v.operands) + ")" : "") +
                       ". Usage: " + usage_line(c));
  if (verbose)
    v.log_level = "debug";
  else if (quiet)
    v.log_level = "warn";
  const std::vector<std::string> levels = {"trace", "debug", "info", "warn", "error", "off"};
  if (std::find(levels.begin(), levels.end(), v.log_level) == levels.end())
    return usage_error("cspm " + c.name + ": --log-level " + v.log_level +
                       ": expected trace, debug, info, warn, error or off");
  const auto positive = [&](const char* option, int value) -> std::optional<int> {
    if (!vm.count(option) || value >= 1) return std::nullopt;
    return usage_error("cspm " + c.name + ": --" + option + " " + std::to_string(value) +
                       ": expected a positive number");
  };
  for (const auto& [option, value] : {std::pair<const char*, int>{"threads", v.threads},
                                      {"repeat", v.repeat},
                                      {"jobs", v.jobs},
                                      {"threads-per-job", v.threads_per_job}})
    if (const auto rc = positive(option, value)) return rc;
  // Threads beyond a few per core only cost (and a hundred thousand of them crash the OpenMP
  // run time as it creates their stacks).
  const int max_threads = kThreadsPerCore * std::max(1, omp_get_num_procs());
  for (const auto& [option, value] : {std::pair<const char*, int>{"threads", v.threads},
                                      {"threads-per-job", v.threads_per_job},
                                      {"jobs", v.jobs}})
    if (vm.count(option) && value > max_threads)
      return usage_error("cspm " + c.name + ": --" + option + " " + std::to_string(value) +
                         ": expected at most " + std::to_string(max_threads) + " (" +
                         std::to_string(kThreadsPerCore) + " per core of the " +
                         std::to_string(omp_get_num_procs()) + " of this machine)");
  if (v.format != "text" && v.format != "markdown") {
    std::string msg = "cspm " + c.name + ": --format " + v.format +
                      ": unknown format. Valid formats are: (text, markdown)";
    const auto near = closest_match(v.format, {"text", "markdown"});
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    return usage_error(msg);
  }
  return std::nullopt;
}

}  // namespace cspm::cli
