// The cspm command line: run, check, bench, study, plugins (docs/user/command-line.md).
// Exit codes: 0 completed, 1 internal error, 2 bad input, 3 unstable (see cspm/errors.hpp).
#include <malloc.h>
#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/registry.hpp>
#include <cspm/simulation.hpp>
#include <cspm/version.hpp>
#include <cspm_internal/loader.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "study_runner.hpp"

namespace po = boost::program_options;

namespace {

const char* kUsage =
    R"(cspm )" CSPM_VERSION R"( - stabilized Corrective Smoothed Particle Method for shock waves
and their reflection from fixed and moving walls.

Usage:
  cspm run DECK [--set section.key=value ...] [-o DIR] [--threads N]
  cspm check DECK [--set ...]        validate a deck (plugins, keys, values, scene) without running
  cspm bench DECK [--repeat K] [--set ...]
                                     run a deck K times without output; print the median wall
                                     time, particle-steps/s, pair interactions/s, the time share
                                     of each phase and the peak memory
  cspm study STUDY.ini [--jobs N] [-o DIR] [--dry-run] [--force] [--no-charts]
                                     run a matrix of cases (docs/user/studies.md) in parallel,
                                     skipping cached ones; write DIR/study.csv and its charts
  cspm plugins [NAME...] [--format F] list the plugins by family, or describe some (parameters);
                                     --format markdown writes the plugin reference
                                     (docs/reference/plugins.md)
  cspm --help | --version

A deck is an INI (.ini) or XML (.xml) file: share/decks/ has examples, docs/user/decks.md
the keys.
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
  for (const auto& c : e.study_columns)
    std::cout << "  study.csv column " << c.name << ": " << c.doc << "\n";
}

// `cspm plugins --format markdown`: the plugin reference (docs/reference/plugins.md). It depends
// on the registry only (library base names, no paths, dates or thread counts), so a test can
// compare it with the checked-in copy.

/// Text for one Markdown table cell: one line, '|' escaped.
std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\n')
      out += ' ';
    else if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

std::string md_default(const cspm::ParamSpec& s) {
  if (s.required()) return "required";
  if (s.optional()) return "optional, no default";
  if (s.default_value->empty()) return "empty";
  return "`" + *s.default_value + "`";
}

/// The accepted values beyond the type: range, choices, or "any".
std::string md_allowed(const cspm::ParamSpec& s) {
  using cspm::ParamType;
  if (s.type == ParamType::Boolean) return "`true`, `false`";
  if (s.type == ParamType::String || s.type == ParamType::StringList) {
    if (s.choices.empty()) return "any";
    std::string out = s.type == ParamType::StringList ? "each of " : "";
    for (std::size_t i = 0; i < s.choices.size(); ++i)
      out += (i ? ", `" : "`") + s.choices[i] + "`";
    return out;
  }
  const std::string range = s.range();
  if (range.empty()) return "any";
  return (s.type == ParamType::RealList ? "each " : "") + range;
}

std::string md_anchor(const cspm::PluginEntry& e) {
  return e.family + "-" + e.name;
}

void describe_markdown(const cspm::PluginEntry& e) {
  const std::string library =
      e.library.empty() ? "built in" : std::filesystem::path(e.library).filename().string();
  std::cout << "<a id=\"" << md_anchor(e) << "\"></a>\n\n### " << e.name << "\n\n"
            << e.description << "\n\n"
            << "Family: `" << e.family << "`. Dimensions: " << e.dimensions() << ". Library: `"
            << library << "`.\n\n";
  if (e.params.specs().empty()) {
    std::cout << "No parameters.\n\n";
  } else {
    std::cout << "| Parameter | Type | Default | Allowed | Description |\n"
              << "| --- | --- | --- | --- | --- |\n";
    for (const auto& s : e.params.specs())
      std::cout << "| `" << s.name << "` | " << cspm::to_string(s.type) << " | "
                << md_cell(md_default(s)) << " | " << md_cell(md_allowed(s)) << " | "
                << md_cell(s.doc) << " |\n";
    std::cout << "\n";
  }
  if (e.study_columns.empty()) return;
  std::cout << "Columns it adds to `study.csv`:\n\n| Column | Description |\n| --- | --- |\n";
  for (const auto& c : e.study_columns)
    std::cout << "| `" << c.name << "` | " << md_cell(c.doc) << " |\n";
  std::cout << "\n";
}

void reference_markdown(const cspm::Registry& reg) {
  std::cout << "# Plugin reference\n\n"
            << "Generated from the plugin registry by `cspm plugins --format markdown`; do not "
               "edit it by hand.\n"
            << "Each plugin is chosen by name in a deck, and its parameters are keys of its "
               "section (see\n[docs/user/decks.md](../user/decks.md)). "
               "`cspm plugins NAME` prints the same for one plugin.\n\n";
  std::cout << "Families:";
  for (const auto& f : cspm::families())
    std::cout << (f == cspm::families().front() ? " " : ", ") << "[" << f << "](#" << f << ")";
  std::cout << ".\n\n";
  for (const auto& f : cspm::families()) {
    std::cout << "## " << f << "\n\n";
    const auto names = reg.names(f);
    if (names.empty()) {
      std::cout << "No plugins registered.\n\n";
      continue;
    }
    std::cout << "| Plugin | Dimensions | Description |\n| --- | --- | --- |\n";
    for (const auto& name : names) {
      const auto* e = reg.find(f, name);
      std::cout << "| [`" << name << "`](#" << md_anchor(*e) << ") | " << e->dimensions() << " | "
                << md_cell(e->description) << " |\n";
    }
    std::cout << "\n";
    for (const auto& name : names) describe_markdown(*reg.find(f, name));
  }
}

int list_plugins(const std::vector<std::string>& names, const std::string& format = "text") {
  cspm::PluginLoader::instance().load_all();
  const auto& reg = cspm::Registry::instance();
  const bool markdown = format == "markdown";
  if (names.empty() && markdown) {
    reference_markdown(reg);
    return cspm::kExitCompleted;
  }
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
        if (markdown)
          describe_markdown(*e);
        else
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

/// `cspm bench`: K runs without output; medians of wall time and rates, phase shares, peak RSS.
int bench(const cspm::Deck& deck, int repeat, int threads) {
  if (repeat < 1) throw cspm::InputError("--repeat " + std::to_string(repeat) + ": expected >= 1");
  cspm::RunOptions ro;
  ro.write_output = false;
  ro.progress = false;
  ro.threads = threads;
  std::vector<cspm::RunResult> runs;
  for (int k = 0; k < repeat; ++k) {
    runs.push_back(cspm::run_deck(deck, ro));
    if (runs.back().exit_code != cspm::kExitCompleted) {
      std::printf("run %d: %s (%s)\n", k + 1, runs.back().status.c_str(),
                  runs.back().message.c_str());
      return runs.back().exit_code;
    }
  }
  std::sort(runs.begin(), runs.end(),
            [](const auto& a, const auto& b) { return a.wall_seconds < b.wall_seconds; });
  const cspm::RunResult& m = runs[runs.size() / 2];
  double phases = 0;
  for (const auto& [k, v] : m.phase_seconds)
    if (k != "integrate") phases += v;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("%s: %ld particles, %ld steps, %ld rate evaluations, %d run(s), threads %d\n",
              deck.path().c_str(), m.particles, m.steps, m.rate_evaluations, repeat,
              omp_get_max_threads());
  std::printf("median wall time        %.4f s (min %.4f, max %.4f)\n", m.wall_seconds,
              runs.front().wall_seconds, runs.back().wall_seconds);
  std::printf("particle-steps / s      %.4g  (%.3f us per particle-step)\n",
              double(m.particles) * double(m.steps) / m.wall_seconds,
              1e6 * m.wall_seconds / (double(m.particles) * double(m.steps)));
  std::printf("pair interactions / s   %.4g  (%.1f neighbours per particle)\n",
              m.pair_entries / m.wall_seconds,
              m.pair_entries / double(std::max(1L, m.rate_evaluations)) / double(m.particles));
  for (const auto& [k, v] : m.phase_seconds)
    if (k != "integrate")
      std::printf("  %-14s %8.4f s  %5.1f %%\n", k.c_str(), v, 100 * v / m.wall_seconds);
  std::printf("  %-14s %8.4f s  %5.1f %%\n", "other", m.wall_seconds - phases,
              100 * (m.wall_seconds - phases) / m.wall_seconds);
  std::printf("peak memory             %.1f MB (%.0f bytes per particle)\n",
              double(ru.ru_maxrss) / 1024, 1024.0 * double(ru.ru_maxrss) / double(m.particles));
  return cspm::kExitCompleted;
}

}  // namespace

int main(int argc, char** argv) {
  // Arrays sized by the particles with their mirror ghosts (the particle arrays themselves,
  // the Verlet list's reference positions) are reallocated whenever the ghost count changes.
  // glibc maps a block above 128 KiB anew and unmaps it when freed, so every such resize paid
  // its page faults again. Blocks up to 32 MiB stay in the heap instead, which is never trimmed
  // (BigVector maps its own).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  auto logger = spdlog::stderr_color_mt("cspm");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  po::options_description opts(kUsage);
  std::vector<std::string> sets;
  std::string outdir, log_level = "info";
  int threads = 0, repeat = 3, jobs = 1, threads_per_job = 0;
  opts.add_options()("help,h", "show this help")("version", "show the version")(
      "set", po::value(&sets)->composing(),
      "override a deck value: --set section.key=value (repeatable)")(
      "output,o", po::value(&outdir), "output folder (overrides [output] dir)")(
      "threads", po::value(&threads),
      "OpenMP threads (default: OMP_NUM_THREADS, else one per 5000 particles up to the number "
      "of cores; on a shared machine also set OMP_WAIT_POLICY=passive, see "
      "docs/performance.md); results do not depend on it")(
      "log-level", po::value(&log_level), "trace, debug, info (default), warn, error, off")(
      "quiet,q", "only warnings and errors")("verbose,v", "debug output")(
      "no-progress", "no progress lines")("repeat", po::value(&repeat),
                                          "bench: number of runs (default 3)")(
      "jobs,j", po::value(&jobs), "study: cases run at once (default 1)")(
      "threads-per-job", po::value(&threads_per_job),
      "study: threads of each case (default: the study's threads_per_job, else 1)")(
      "dry-run", "study: list the cases (cached or to run), run nothing")(
      "force", "study: rerun cached cases")("no-charts", "study: do not call plot_study.py");
  std::string format = "text";
  opts.add_options()("format", po::value(&format),
                     "plugins: text (default) or markdown (the plugin reference of "
                     "docs/reference/plugins.md)");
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
  if (format != "text" && format != "markdown") {
    std::string msg =
        "cspm: --format " + format + ": unknown format. Valid formats are: (text, markdown)";
    const auto near = cspm::closest_match(format, {"text", "markdown"});
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    std::fprintf(stderr, "%s\n", msg.c_str());
    return cspm::kExitBadInput;
  }
  if (vm.count("threads")) {
    if (threads < 1) {
      std::fprintf(stderr, "cspm: --threads %d: expected a positive number\n", threads);
      return cspm::kExitBadInput;
    }
  }

  const std::string& cmd = positional[0];
  try {
    if (cmd == "plugins") return list_plugins({positional.begin() + 1, positional.end()}, format);
    if (cmd != "run" && cmd != "check" && cmd != "bench" && cmd != "study") {
      std::string msg = "cspm: unknown command '" + cmd +
                        "'. Valid commands are: (run, check, bench, study, plugins)";
      const auto near = cspm::closest_match(cmd, {"run", "check", "bench", "study", "plugins"});
      if (!near.empty()) msg += ". Did you mean '" + near + "'?";
      std::fprintf(stderr, "%s\n", msg.c_str());
      return cspm::kExitBadInput;
    }
    if (positional.size() != 2) {
      std::fprintf(stderr, "cspm %s: expected exactly one %s file (see cspm --help)\n", cmd.c_str(),
                   cmd == "study" ? "STUDY" : "DECK");
      return cspm::kExitBadInput;
    }
    if (cmd == "study") {
      const auto spec = cspm::study::load_spec(positional[1]);
      if (jobs < 1 || (vm.count("threads-per-job") && threads_per_job < 1))
        throw cspm::InputError("--jobs and --threads-per-job: expected positive numbers");
      cspm::study::Options so{outdir.empty() ? spec.name + "_output" : outdir,
                              std::filesystem::read_symlink("/proc/self/exe").string(),
                              jobs,
                              threads_per_job,
                              vm.count("force") > 0,
                              vm.count("dry-run") > 0,
                              !vm.count("no-charts")};
      return cspm::study::run_study(spec, so);
    }
    const cspm::Deck deck = cspm::Deck::load(positional[1], sets);
    if (cmd == "check") {
      const std::string what = cspm::check_deck(deck);
      std::cout << positional[1] << ": OK (" << what << ")\n";
      return cspm::kExitCompleted;
    }
    if (cmd == "bench") return bench(deck, repeat, threads);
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
