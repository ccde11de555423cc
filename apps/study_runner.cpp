// The study runner: validates every case, skips cached ones, runs the rest as child processes
// (posix_spawn, --jobs at a time), writes study.csv in case order and calls plot_study.py.
#include "study_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cspm/atomic_file.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/simulation.hpp>
#include <cspm/version.hpp>
#include <cspm_internal/json_text.hpp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "study_table.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace cspm::study {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;  // SIGINT / SIGTERM: stop the running cases and exit
extern "C" void on_signal(int sig) {
  g_stop = sig;
}

/// Every case writes no frames; a study's cases are compared through summary.json only.
const char* kNoFrames = "output.frames=false";

std::vector<std::string> all_sets(const Case& c) {
  auto sets = c.sets;
  sets.emplace_back(kNoFrames);
  return sets;
}

std::string case_text(const Case& c, const std::vector<std::string>& argv) {
  std::string s = "case: " + c.label() + "\ndeck: " + c.deck + "\ncommand:";
  for (const auto& a : argv) s += " '" + a + "'";
  return s + "\n";
}

bool cached(const std::string& dir) {
  const std::string summary = dir + "/summary.json";
  if (!fs::is_regular_file(summary)) return false;
  try {
    // A case stopped by a signal, a crash or a disk that could not take its files says nothing
    // of the case itself: it is run again.
    const internal::OrderedJson s = internal::read_json_file(summary);
    const std::string st = s.value("status", "");
    return !st.empty() && st != "interrupted" && st != "crashed" &&
           !(st == "failed" && s.value("message", "").rfind("cannot ", 0) == 0);
  } catch (const std::exception&) {
    return false;
  }
}

/// Starts `argv` with stdout and stderr to `log`; returns the child's pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

std::string duration(double s) {
  char buf[32];
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  return buf;
}

/// plot_study.py next to the program (install: <prefix>/share/cspm/scripts) or in the source tree.
std::string find_plot_script(const std::string& program) {
  const fs::path exe = fs::weakly_canonical(program).parent_path();
  for (const fs::path& p : {exe / "../share/cspm/scripts/plot_study.py",
                            fs::path(CSPM_SOURCE_SHARE) / "scripts/plot_study.py"})
    if (fs::is_regular_file(p)) return p.lexically_normal().string();
  return "";
}

int draw_charts(const Spec& spec, const Options& o, const std::string& csv) {
  const std::string script = find_plot_script(o.program);
  if (script.empty()) {
    std::fprintf(stderr, "cspm study: warning: plot_study.py not found, no charts\n");
    return kExitCompleted;
  }
  const char* py = std::getenv("PYTHON");
  std::vector<std::string> argv = {py && *py ? py : "/usr/bin/python3",
                                   script,
                                   csv,
                                   "--out",
                                   o.out_dir,
                                   "--title",
                                   spec.name,
                                   "--kinds"};
  for (const auto& k : spec.charts.kinds) argv.push_back(k);
  for (const auto& [k, v] : spec.charts.options) {
    argv.push_back("--" + k);
    argv.push_back(v);
  }
  const std::string log = o.out_dir + "/charts.log";
  int status = 0;
  waitpid(spawn(argv, log), &status, 0);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (rc == 77) {
    std::fprintf(stderr, "cspm study: warning: %s lacks matplotlib, no charts (see %s)\n",
                 argv[0].c_str(), log.c_str());
    return kExitCompleted;
  }
  if (rc != 0) {
    // Its error lines (a chart with no data, a bad reference file) say what to change.
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (line.find(": error: ") != std::string::npos)
        std::fprintf(stderr, "cspm study: %s\n", line.c_str());
    std::fprintf(stderr, "cspm study: charts failed (exit %d), see %s\n", rc, log.c_str());
    return kExitInternal;
  }
  std::fprintf(stderr, "cspm study: charts in %s (log %s)\n", o.out_dir.c_str(), log.c_str());
  return kExitCompleted;
}

}  // namespace

std::string case_hash(const Case& c) {
  const Deck deck = Deck::load(c.deck, all_sets(c));
  std::string text = std::string("cspm ") + CSPM_VERSION + "\n";
  for (const auto& [k, v] : deck.flat()) text += k + "=" + v + "\n";
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

int run_study(const Spec& spec, const Options& o) {
  const std::size_t n = spec.cases.size();
  std::vector<std::string> hashes(n);
  std::vector<double> work(n);  // estimated cost, particles^2 (1D: steps grow with particles)
  for (std::size_t i = 0; i < n; ++i) {
    const Case& c = spec.cases[i];
    try {
      hashes[i] = case_hash(c);
      const std::string what = check_deck(Deck::load(c.deck, all_sets(c)));  // "N particles ..."
      work[i] = std::pow(std::strtod(what.c_str(), nullptr), 2.0);
    } catch (const InputError& e) {
      throw InputError(spec.path + ": case " + c.label() + ": " + e.what());
    }
  }
  // After the checks: they loaded the plugins, whose postprocessors declare columns.
  const std::vector<std::string> columns = result_columns();
  for (const auto& a : spec.axes)
    for (const auto& c : columns)
      if (a == c || a == "case")
        throw InputError(spec.path + ": axis name '" + a +
                         "' is also a column of study.csv; give the axis another name");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i)
    if (!seen.emplace(hashes[i], i).second)
      throw InputError(spec.path + ": cases " + spec.cases[seen[hashes[i]]].label() + " and " +
                       spec.cases[i].label() +
                       " run the same deck (an axis value changes nothing)");

  const fs::path cases_dir = fs::path(o.out_dir) / "cases";
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i)
    if (o.force || !cached((cases_dir / hashes[i]).string())) todo.push_back(i);
  if (o.dry_run) {
    std::printf("%s: %zu cases, %zu to run, %zu cached (in %s)\n", spec.path.c_str(), n,
                todo.size(), n - todo.size(), cases_dir.c_str());
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool run = k < todo.size() && todo[k] == i;
      k += run;
      std::printf("%s  %-6s  %s\n", hashes[i].c_str(), run ? "run" : "cached",
                  spec.cases[i].label().c_str());
    }
    return kExitCompleted;
  }
  // The costliest cases first, so that the last ones to finish are short.
  std::stable_sort(todo.begin(), todo.end(),
                   [&](std::size_t a, std::size_t b) { return work[a] > work[b]; });
  double work_left = 0;
  for (std::size_t i : todo) work_left += work[i];
  const double work_total = work_left;
  fs::create_directories(cases_dir);
  std::fprintf(stderr, "cspm study %s: %zu cases, %zu cached, %zu to run, %d at a time\n",
               spec.name.c_str(), n, n - todo.size(), todo.size(), o.jobs);

  const int threads = o.threads_per_job > 0 ? o.threads_per_job : spec.threads_per_job;
  std::map<pid_t, std::size_t> running;
  std::map<std::size_t, int> exit_codes;
  std::size_t next = 0, done = 0;
  const auto start = Clock::now();
  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: waitpid returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && int(running.size()) < o.jobs) {
      const std::size_t i = todo[next++];
      const fs::path dir = cases_dir / hashes[i];
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::vector<std::string> argv = {o.program, "run", spec.cases[i].deck};
      for (const auto& s : all_sets(spec.cases[i])) argv.insert(argv.end(), {"--set", s});
      argv.insert(argv.end(), {"-o", dir.string(), "--threads", std::to_string(threads), "-q",
                               "--no-progress"});
      write_text_atomically((dir / "case.txt").string(), case_text(spec.cases[i], argv));
      running[spawn(argv, (dir / "log.txt").string())] = i;
    }
    int status = 0;
    const pid_t pid = g_stop ? -1 : waitpid(-1, &status, 0);
    if (g_stop) {  // the interrupted cases say so in their summary.json: they rerun on resume
      for (const auto& [p, i] : running) kill(p, SIGTERM);
      for (const auto& [p, i] : running) waitpid(p, &status, 0);
      std::fprintf(stderr, "cspm study: interrupted; %zu of %zu cases done, rerun to resume\n",
                   n - todo.size() + done, n);
      return 128 + g_stop;
    }
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    exit_codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ++done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    work_left -= work[i];
    const double eta = elapsed / std::max(1.0, work_total - work_left) * work_left;
    const fs::path summary = cases_dir / hashes[i] / "summary.json";
    const std::string what = fs::is_regular_file(summary)
                                 ? read_summary(summary.string())["status"]
                                 : "failed (exit " + std::to_string(exit_codes[i]) + ")";
    std::fprintf(stderr, "[%zu/%zu] ran %s %s: %s (ETA %s)\n", done, todo.size(), hashes[i].c_str(),
                 spec.cases[i].label().c_str(), what.c_str(), duration(eta).c_str());
  }

  std::vector<Row> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path summary = cases_dir / hashes[i] / "summary.json";
    if (fs::is_regular_file(summary)) {
      rows[i] = read_summary(summary.string());
    } else {
      rows[i]["status"] = "failed";
      rows[i]["exit_code"] = std::to_string(exit_codes.count(i) ? exit_codes[i] : -1);
    }
  }
  const std::string csv = (fs::path(o.out_dir) / "study.csv").string();
  write_csv(csv, spec.axes, spec.cases, hashes, rows);
  std::fprintf(stderr, "cspm study %s: %s\n", spec.name.c_str(), csv.c_str());
  if (!o.charts || spec.charts.kinds.empty()) return kExitCompleted;
  return draw_charts(spec, o, csv);
}

}  // namespace cspm::study
