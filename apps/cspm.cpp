// The cspm command line: run, check, bench, study, plugins (docs/user/command-line.md).
// Exit codes: 0 completed, 1 internal error, 2 bad input, 3 unstable, 4 interrupted, 5 output
// not written, 6 max_steps reached (cspm/errors.hpp).
#include <malloc.h>
#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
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

#include "command_line.hpp"
#include "study_runner.hpp"

namespace {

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

/// What an operand of `cspm plugins` is, by its extension: plugin names have no dots.
enum class Operand { Name, Deck, Library };

Operand operand_kind(const std::string& a) {
  const std::string ext = std::filesystem::path(a).extension().string();
  if (ext == ".ini" || ext == ".xml") return Operand::Deck;
  if (ext == ".so") return Operand::Library;
  return Operand::Name;
}

/// Loads a deck's [plugins] libraries and paths, or one library file; returns the libraries it
/// added beyond those loaded before it. A library named on the command line is its own answer,
/// even when a default folder had loaded it already (its key as the loader records it).
std::vector<std::string> load_operand(const std::string& a, Operand kind) {
  auto& loader = cspm::PluginLoader::instance();
  if (kind == Operand::Library) {
    loader.load_file(a);
    std::error_code ec;
    const std::filesystem::path key = std::filesystem::weakly_canonical(a, ec);
    return {ec ? a : key.string()};
  }
  std::vector<std::string> before;
  for (const auto& l : loader.libraries()) before.push_back(l.path);
  cspm::load_plugins(cspm::Deck::load(a));
  std::vector<std::string> added;
  for (const auto& l : loader.libraries())
    if (std::find(before.begin(), before.end(), l.path) == before.end()) added.push_back(l.path);
  return added;
}

/// `cspm plugins DECK|FILE.so`: the plugins of the libraries it loaded, by family; false when
/// there are none.
bool list_added(const std::string& operand, Operand kind, const std::vector<std::string>& libraries,
                bool markdown) {
  const auto& reg = cspm::Registry::instance();
  std::vector<const cspm::PluginEntry*> added;
  for (const auto& f : cspm::families())
    for (const auto& name : reg.names(f))
      if (const auto* e = reg.find(f, name);
          std::find(libraries.begin(), libraries.end(), e->library) != libraries.end())
        added.push_back(e);
  if (markdown) {
    for (const auto* e : added) describe_markdown(*e);
    return !added.empty();
  }
  if (libraries.empty()) {
    std::cout << operand << ": its [plugins] section loads no library beyond those of the "
              << "plugin folders (" << cspm::join(cspm::PluginLoader::instance().default_dirs())
              << ")\n";
    return false;
  }
  if (kind == Operand::Library)
    std::cout << libraries.front() << " registers:\n";
  else
    std::cout << operand << " loads " << cspm::join(libraries) << ", adding:\n";
  std::string family;
  for (const auto* e : added) {
    if (e->family != family) std::cout << "  " << (family = e->family) << ":\n";
    std::cout << "    " << e->name << " - " << e->description << "\n";
  }
  if (added.empty()) std::cout << "  no plugin\n";
  return !added.empty();
}

int list_loaded(const std::vector<std::string>& operands, const std::string& format);

/// `cspm plugins [NAME | DECK | FILE.so ...]`: DECK and FILE.so operands are loaded first, so
/// that a NAME may be one of their plugins; without a NAME, what each of them adds is listed.
int list_plugins(const std::vector<std::string>& operands, const std::string& format) {
  // A library of the plugin folders that does not load is named at the end, after what does.
  std::vector<std::string> broken;
  cspm::PluginLoader::instance().load_all({}, {}, &broken);
  const int done = list_loaded(operands, format);
  for (const auto& b : broken) std::fprintf(stderr, "cspm: error: %s\n", b.c_str());
  return broken.empty() ? done : cspm::kExitBadInput;
}

int list_loaded(const std::vector<std::string>& operands, const std::string& format) {
  const auto& reg = cspm::Registry::instance();
  const bool markdown = format == "markdown";
  std::vector<std::string> names;
  struct Loaded {
    std::string operand;
    Operand kind;
    std::vector<std::string> libraries;
  };
  std::vector<Loaded> loaded;
  for (const auto& a : operands) {
    const Operand kind = operand_kind(a);
    if (kind == Operand::Name)
      names.push_back(a);
    else
      loaded.push_back({a, kind, load_operand(a, kind)});
  }
  if (names.empty() && !loaded.empty()) {
    bool any = false;
    for (const auto& l : loaded) any = list_added(l.operand, l.kind, l.libraries, markdown) || any;
    if (any && !markdown)
      std::cout << "\n`cspm plugins " << loaded.front().operand << " NAME` describes one.\n";
    return cspm::kExitCompleted;
  }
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
      if (loaded.empty()) msg += ". A deck's own plugins are seen with `cspm plugins DECK NAME`";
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
  cspm::cli::Values v;
  if (const auto done = cspm::cli::parse(argc, argv, v)) return *done;
  if (v.version) {
#ifdef CSPM_MPI
    const char* mpi = ", MPI";  // distributed runs: mpirun -np N cspm run DECK
#else
    const char* mpi = "";
#endif
    std::cout << "cspm " << CSPM_VERSION << " (plugin ABI " << CSPM_PLUGIN_ABI_VERSION << ", "
              << CSPM_BUILD_FLAVOUR << mpi << ")\n";
    return cspm::kExitCompleted;
  }
  spdlog::set_level(spdlog::level::from_str(v.log_level));  // parse() checked the name

  const std::string& cmd = v.command;
  try {
    if (cmd == "plugins") return list_plugins(v.operands, v.format);
    const std::string& file = v.operands.at(0);
    if (cmd == "study") {
      const auto spec = cspm::study::load_spec(file);
      cspm::study::Options so{v.output_dir.empty() ? spec.name + "_output" : v.output_dir,
                              std::filesystem::read_symlink("/proc/self/exe").string(),
                              v.jobs,
                              v.threads_per_job,
                              v.force,
                              v.dry_run,
                              !v.no_charts};
      return cspm::study::run_study(spec, so);
    }
    const bool resume = cmd == "resume";  // its operand is the run folder
    const cspm::Deck deck = [&] {
      if (!resume) return cspm::Deck::load(file, v.sets);
      auto [path, sets] = cspm::checkpoint_deck(file);  // the run's --set, then today's
      sets.insert(sets.end(), v.sets.begin(), v.sets.end());
      return cspm::Deck::load(path, sets);
    }();
    if (cmd == "check") {
      const std::string what = cspm::check_deck(deck);  // a summary line, then the walls
      const std::size_t eol = what.find('\n');
      std::cout << file << ": OK (" << what.substr(0, eol) << ")\n"
                << (eol == std::string::npos ? "" : what.substr(eol + 1));
      return cspm::kExitCompleted;
    }
    if (cmd == "bench") return bench(deck, v.repeat, v.threads);
    cspm::RunOptions ro;
    ro.output_dir = v.output_dir;
    ro.restart = resume ? file : v.restart;
    ro.progress = !v.no_progress;
    ro.threads = v.threads;
    ro.command.assign(argv, argv + argc);
    const cspm::RunResult r = cspm::run_deck(deck, ro);
    std::cout << "status: " << r.status << (r.message.empty() ? "" : " (" + r.message + ")")
              << "\nsteps: " << r.steps << ", t = " << r.t_final << ", wall time " << r.wall_seconds
              << " s\noutput: " << r.output_dir << "\n";
    if (!r.errors.empty()) {
      std::cout << "mean |error| against the exact solution:";
      for (const auto& [name, value] : r.errors) std::cout << " " << name << " " << value;
      std::cout << "\n";
    }
    return r.exit_code;
  } catch (const cspm::InputError& e) {
    std::fprintf(stderr, "cspm: error: %s\n", e.what());
    return cspm::kExitBadInput;
  } catch (const cspm::OutputError& e) {
    std::fprintf(stderr, "cspm: error: %s\n", e.what());
    return cspm::kExitOutput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cspm: internal error: %s\n", e.what());
    return cspm::kExitInternal;
  } catch (...) {  // a plugin's throw 42: an error, not std::terminate
    std::fprintf(stderr,
                 "cspm: internal error: an exception that is no std::exception (thrown by a "
                 "plugin?)\n");
    return cspm::kExitInternal;
  }
}
