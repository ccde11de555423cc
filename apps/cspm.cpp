// The cspm command line: run | check | plugins [NAME] | --help | --version (DESIGN.md).
// Exit codes: 0 completed, 1 internal error, 2 bad input, 3 unstable (see cspm/errors.hpp).
#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/loader.hpp>
#include <cspm/registry.hpp>
#include <cspm/simulation.hpp>
#include <cspm/version.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace po = boost::program_options;

namespace {

const char* kUsage =
    R"(cspm )" CSPM_VERSION R"( - stabilized Corrective Smoothed Particle Method for shock waves
and their reflection from fixed and moving walls.

Usage:
  cspm run DECK [--set section.key=value ...] [-o DIR] [--threads N]
  cspm check DECK [--set ...]        validate a deck (plugins, keys, values, scene) without running
  cspm plugins [NAME]                list the plugins by family, or describe one (its parameters)
  cspm --help | --version

A deck is an INI (.ini) or XML (.xml) file; see share/decks/ and README.md.
Exit codes: 0 completed, 1 internal error, 2 bad input, 3 run stopped as unstable.
Plugins are loaded from <libdir>/cspm/plugins, then CSPM_PLUGIN_PATH (':'-separated folders),
then the deck's [plugins] paths and libraries.

Options)";

void describe(const cspm::PluginEntry& e) {
  std::cout << e.family << " " << e.name << ": " << e.description << "\n"
            << "  dimensions: " << e.dimensions() << "\n  library: " << e.library << "\n";
  if (e.params.specs().empty()) std::cout << "  parameters: none\n";
  for (const auto& s : e.params.specs()) {
    std::cout << "  " << s.name << " (" << s.expected() << "; "
              << (s.required() ? std::string("required")
                  : s.optional()
                      ? std::string("optional")
                      : "default " + (s.default_value->empty() ? "empty" : *s.default_value))
              << ")\n      " << s.doc << "\n";
  }
}

int list_plugins(const std::vector<std::string>& names) {
  cspm::PluginLoader::instance().load_all();
  const auto& reg = cspm::Registry::instance();
  if (names.empty()) {
    for (const auto& f : cspm::families()) {
      const auto n = reg.names(f);
      if (n.empty()) continue;
      std::cout << f << ":\n";
      for (const auto& name : n)
        std::cout << "  " << name << " - " << reg.find(f, name)->description << "\n";
    }
    std::cout << "\n`cspm plugins NAME` describes one. Plugin folders searched: "
              << cspm::join(cspm::PluginLoader::instance().searched()) << "\n";
    return cspm::kExitCompleted;
  }
  for (const auto& name : names) {
    bool found = false;
    for (const auto* e : reg.entries())
      if (e->name == name) {
        describe(*e);
        found = true;
      }
    if (!found) {
      std::vector<std::string> all;
      for (const auto* e : reg.entries()) all.push_back(e->name);
      std::string msg = "unknown plugin '" + name + "'. Valid names are: (" + cspm::join(all) + ")";
      const auto near = cspm::closest_match(name, all);
      if (!near.empty()) msg += ". Did you mean '" + near + "'?";
      throw cspm::InputError(msg);
    }
  }
  return cspm::kExitCompleted;
}

}  // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("cspm");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  po::options_description opts(kUsage);
  std::vector<std::string> sets;
  std::string outdir, log_level = "info";
  int threads = 0;
  opts.add_options()("help,h", "show this help")("version", "show the version")(
      "set", po::value(&sets)->composing(),
      "override a deck value: --set section.key=value (repeatable)")(
      "output,o", po::value(&outdir), "output folder (overrides [output] dir)")(
      "threads", po::value(&threads),
      "OpenMP threads (default: OMP_NUM_THREADS, else one per 5000 particles up to the number "
      "of cores); results do not depend on it")("log-level", po::value(&log_level),
                                                "trace, debug, info (default), warn, error, off")(
      "quiet,q", "only warnings and errors")("verbose,v", "debug output")("no-progress",
                                                                          "no progress lines");
  po::options_description hidden;
  std::vector<std::string> positional;
  hidden.add_options()("args", po::value(&positional));
  po::positional_options_description pos;
  pos.add("args", -1);
  po::options_description all;
  all.add(opts).add(hidden);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::fprintf(stderr, "cspm: %s (see cspm --help)\n", e.what());
    return cspm::kExitBadInput;
  }
  if (vm.count("help") || (positional.empty() && !vm.count("version"))) {
    std::cout << opts << "\n";
    return positional.empty() && !vm.count("help") ? cspm::kExitBadInput : cspm::kExitCompleted;
  }
  if (vm.count("version")) {
    std::cout << "cspm " << CSPM_VERSION << " (plugin ABI " << CSPM_PLUGIN_ABI_VERSION << ", "
              << CSPM_BUILD_FLAVOUR << ")\n";
    return cspm::kExitCompleted;
  }
  if (vm.count("quiet")) log_level = "warn";
  if (vm.count("verbose")) log_level = "debug";
  const auto level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    std::fprintf(stderr, "cspm: --log-level %s: expected trace, debug, info, warn, error or off\n",
                 log_level.c_str());
    return cspm::kExitBadInput;
  }
  spdlog::set_level(level);
  if (vm.count("threads")) {
    if (threads < 1) {
      std::fprintf(stderr, "cspm: --threads %d: expected a positive number\n", threads);
      return cspm::kExitBadInput;
    }
  }

  const std::string& cmd = positional[0];
  try {
    if (cmd == "plugins") return list_plugins({positional.begin() + 1, positional.end()});
    if (cmd != "run" && cmd != "check") {
      std::string msg =
          "cspm: unknown command '" + cmd + "'. Valid commands are: (run, check, plugins)";
      const auto near = cspm::closest_match(cmd, {"run", "check", "plugins"});
      if (!near.empty()) msg += ". Did you mean '" + near + "'?";
      std::fprintf(stderr, "%s\n", msg.c_str());
      return cspm::kExitBadInput;
    }
    if (positional.size() != 2) {
      std::fprintf(stderr, "cspm %s: expected exactly one DECK file (see cspm --help)\n",
                   cmd.c_str());
      return cspm::kExitBadInput;
    }
    const cspm::Deck deck = cspm::Deck::load(positional[1], sets);
    if (cmd == "check") {
      const std::string what = cspm::check_deck(deck);
      std::cout << positional[1] << ": OK (" << what << ")\n";
      return cspm::kExitCompleted;
    }
    cspm::RunOptions ro;
    ro.output_dir = outdir;
    ro.progress = !vm.count("no-progress");
    ro.threads = threads;
    const cspm::RunResult r = cspm::run_deck(deck, ro);
    std::cout << "status: " << r.status << (r.message.empty() ? "" : " (" + r.message + ")")
              << "\nsteps: " << r.steps << ", t = " << r.t_final << ", wall time " << r.wall_seconds
              << " s\noutput: " << r.output_dir << "\n";
    if (!r.errors.empty()) {
      std::cout << "mean |error| against the exact solution:";
      for (const auto& [k, v] : r.errors) std::cout << " " << k << " " << v;
      std::cout << "\n";
    }
    return r.exit_code;
  } catch (const cspm::InputError& e) {
    std::fprintf(stderr, "cspm: error: %s\n", e.what());
    return cspm::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cspm: internal error: %s\n", e.what());
    return cspm::kExitInternal;
  }
}
