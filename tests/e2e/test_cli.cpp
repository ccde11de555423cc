// The command line: help, version, each subcommand's own options, plugins listing (built in, a
// deck's, a library's), check, and the distinct exit codes (0, 1, 2, 3) of command-line.md.
#include <gtest/gtest.h>

#include <cspm/registry.hpp>
#include <filesystem>
#include <fstream>

#include "support.hpp"

namespace cspm {
namespace {

int cspm(const std::string& args, std::string* out) {
  return test::run_command(std::string(CSPM_PROGRAM) + " " + args, out);
}

const std::string kDeck = std::string(CSPM_SOURCE_DIR) + "/share/decks/shock_tube_1d.ini";
const std::string kStudy = std::string(CSPM_SOURCE_DIR) + "/share/studies/shock_tube_1d.ini";

bool has(const std::string& out, const std::string& what) {
  return out.find(what) != std::string::npos;
}

TEST(Cli, HelpAndVersion) {
  std::string out;
  EXPECT_EQ(cspm("--help", &out), 0);
  EXPECT_NE(out.find("cspm run DECK"), std::string::npos);
  EXPECT_NE(out.find("Exit codes"), std::string::npos);
  EXPECT_NE(out.find("--threads"), std::string::npos);
  EXPECT_EQ(cspm("--version", &out), 0);
  EXPECT_NE(out.find("cspm 0."), std::string::npos);
  EXPECT_EQ(cspm("", &out), 2);  // no command: usage, bad input
}

TEST(Cli, BuildWithoutMpiRefusesToBeOneOfSeveralRanks) {
  // mpirun sets OMPI_COMM_WORLD_SIZE in every process it starts: a build without MPI would run
  // the whole deck in each, into one folder. It stops before anything is written.
  std::string out;
  ASSERT_EQ(cspm("--version", &out), 0);
  if (has(out, "MPI")) GTEST_SKIP() << "an MPI build: mpirun starts it (tests/mpi)";
  const std::string dir = test::scratch_dir("cli_plain_under_mpirun");
  EXPECT_EQ(test::run_command("OMPI_COMM_WORLD_SIZE=2 " + std::string(CSPM_PROGRAM) + " run " +
                                  kDeck + " -o " + dir + " --no-progress",
                              &out),
            2);
  EXPECT_TRUE(has(out, "one of 2 processes, but this cspm is built without MPI")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
}

TEST(Cli, PluginsListsFamiliesAndDescribesOne) {
  std::string out;
  EXPECT_EQ(cspm("plugins", &out), 0);
  for (const char* name : {"kernel:", "cubic_spline", "cell_list", "all_pairs", "cspm", "sph",
                           "ideal_gas", "euler", "ssp_rk2", "artificial_viscosity", "shock_tube"})
    EXPECT_NE(out.find(name), std::string::npos) << name;
  EXPECT_EQ(cspm("plugins artificial_viscosity", &out), 0);
  EXPECT_NE(out.find("alpha (a real number >= 0; default 1)"), std::string::npos) << out;
  EXPECT_EQ(cspm("plugins artificial_viscosty", &out), 2);
  EXPECT_NE(out.find("Did you mean 'artificial_viscosity'?"), std::string::npos) << out;
}

// --format markdown is the plugin reference of docs/reference/ (Docs.PluginReferenceUpToDate
// compares it with the checked-in copy); text stays the default.
TEST(Cli, PluginsFormatMarkdownIsTheReference) {
  std::string out, text;
  EXPECT_EQ(cspm("--help", &out), 0);
  EXPECT_NE(out.find("--format"), std::string::npos) << out;
  EXPECT_EQ(cspm("plugins", &text), 0);
  EXPECT_EQ(cspm("plugins --format text", &out), 0);
  EXPECT_EQ(out, text);
  EXPECT_EQ(cspm("plugins --format markdown", &out), 0) << out;
  EXPECT_EQ(out.rfind("# Plugin reference\n", 0), 0u) << out;
  std::size_t at = 0;  // one section per family, in the order of families()
  for (const auto& family : families()) {
    const auto p = out.find("\n## " + family + "\n", at);
    ASSERT_NE(p, std::string::npos) << family << "\n" << out;
    at = p;
  }
  EXPECT_NE(out.find("### artificial_viscosity\n"), std::string::npos) << out;
  EXPECT_NE(out.find("| Parameter | Type | Default | Allowed | Description |"), std::string::npos);
  EXPECT_NE(out.find("| `alpha` | real | `1` | >= 0 |"), std::string::npos) << out;
  EXPECT_NE(out.find("Library: `cspm_stabilizers.so`"), std::string::npos) << out;
  EXPECT_NE(out.find("required"), std::string::npos) << out;
  // Deterministic: no build path, the same text on another thread count.
  EXPECT_EQ(out.find(CSPM_BINARY_DIR), std::string::npos) << out;
  std::string again;
  EXPECT_EQ(
      test::run_command(
          "OMP_NUM_THREADS=3 " + std::string(CSPM_PROGRAM) + " plugins --format markdown", &again),
      0);
  EXPECT_EQ(again, out);
  // NAME still works, in either format.
  EXPECT_EQ(cspm("plugins artificial_viscosity --format markdown", &out), 0) << out;
  EXPECT_EQ(
      out.rfind("<a id=\"stabilizer-artificial_viscosity\"></a>\n\n### artificial_viscosity", 0),
      0u)
      << out;
  EXPECT_NE(out.find("| `beta` |"), std::string::npos) << out;
  EXPECT_EQ(out.find("# Plugin reference"), std::string::npos) << out;
  EXPECT_EQ(cspm("plugins artificial_viscosity --format text", &out), 0) << out;
  EXPECT_NE(out.find("alpha (a real number >= 0; default 1)"), std::string::npos) << out;
  // An unknown format is bad input, naming the valid ones.
  EXPECT_EQ(cspm("plugins --format html", &out), 2);
  EXPECT_NE(out.find("--format html: unknown format. Valid formats are: (text, markdown)"),
            std::string::npos)
      << out;
  EXPECT_EQ(cspm("plugins --format markdwn", &out), 2);
  EXPECT_NE(out.find("Did you mean 'markdown'?"), std::string::npos) << out;
}

TEST(Cli, CheckAcceptsGoodDeckAndRejectsBadOnes) {
  std::string out;
  EXPECT_EQ(cspm("check " + kDeck, &out), 0) << out;
  EXPECT_NE(out.find("OK (400 particles in 1D"), std::string::npos) << out;
  EXPECT_EQ(cspm("check " + kDeck + " --set kernel.type=nope", &out), 2);
  EXPECT_NE(out.find("unknown kernel 'nope'"), std::string::npos) << out;
  EXPECT_EQ(cspm("check /nonexistent.ini", &out), 2);
  EXPECT_NE(out.find("cannot open the deck"), std::string::npos) << out;
  EXPECT_EQ(cspm("check " + kDeck + " --threads 0", &out), 2);
  EXPECT_EQ(cspm("run", &out), 2);
  EXPECT_EQ(cspm("rnu " + kDeck, &out), 2);
  EXPECT_NE(out.find("Did you mean 'run'?"), std::string::npos) << out;
  EXPECT_EQ(cspm("run " + kDeck + " --bogus", &out), 2);
}

TEST(Cli, BenchPrintsFigures) {
  std::string out;
  EXPECT_EQ(cspm("bench " + kDeck + " --repeat 2 -q --set simulation.t_end=0.05", &out), 0) << out;
  for (const char* what : {"median wall time", "particle-steps / s", "pair interactions / s",
                           "neighbours", "peak memory"})
    EXPECT_NE(out.find(what), std::string::npos) << what << "\n" << out;
  EXPECT_EQ(cspm("bench " + kDeck + " --repeat 0", &out), 2);
}

// --threads holds from the set-up on (the stabilizers' initialize ran on the default count):
// the fixture stabilizer fails unless set up on the deck's thread count. OMP_NUM_THREADS=3
// makes the default differ from both counts asked for.
TEST(Cli, ThreadsHoldFromTheSetUpOn) {
  std::string out;
  const std::string base = "OMP_NUM_THREADS=3 " + std::string(CSPM_PROGRAM) + " run " + kDeck +
                           " -q --no-progress -o " + test::scratch_dir("cli_threads") +
                           " --set simulation.t_end=0.002 --set plugins.libraries=" +
                           CSPM_FIXTURE_DIR
                           "/cspm_fixture_thread_check.so --set "
                           "'stabilizers.list=fixture_thread_check initial_smoothing'";
  for (const int threads : {1, 2}) {
    const std::string n = std::to_string(threads);
    EXPECT_EQ(
        test::run_command(
            base + " --threads " + n + " --set stabilizer.fixture_thread_check.threads=" + n, &out),
        0)
        << out;
  }
  EXPECT_NE(test::run_command(base + " --threads 1 --set stabilizer.fixture_thread_check.threads=2",
                              &out),
            0);
  EXPECT_NE(out.find("set-up on 1 threads, expected 2"), std::string::npos) << out;
}

TEST(Cli, OutputErrorHasItsOwnCode) {
  std::string out;
  // An output folder that cannot be created (a file is in the way) is an environment failure,
  // not the program's (an internal error is exit 1: tests/hostile's plugin_rates_throw_*).
  const std::string dir = test::scratch_dir("cli_output_error");
  test::run_command("touch " + dir + "/file");
  EXPECT_EQ(cspm("run " + kDeck + " -q --no-progress -o " + dir + "/file/sub", &out), 5) << out;
  EXPECT_NE(out.find("cspm: error: cannot create the output folder '" + dir + "/file/sub'"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
}

TEST(Cli, RunPrintsWhereTheOutputWentAndTheError) {
  std::string out;
  const std::string dir = test::scratch_dir("cli_run");
  EXPECT_EQ(cspm("run " + kDeck + " -o " + dir, &out), 0) << out;
  EXPECT_NE(out.find("output: " + dir), std::string::npos) << out;
  EXPECT_NE(out.find("mean |error| against the exact solution"), std::string::npos) << out;
  EXPECT_NE(out.find("step 400"), std::string::npos) << out;  // plain progress lines
}

// Each subcommand has its own options: another subcommand's option (or a typo) is bad input
// (2) naming the subcommand, the option and the options it takes, and nothing runs. The old
// single option list accepted all of these, and `run --jobs 2` ran the whole deck.
TEST(Cli, EachSubcommandRejectsTheOptionsItDoesNotTake) {
  std::string out;
  const std::string dir = test::scratch_dir("cli_wrong_option");
  EXPECT_EQ(cspm("run " + kDeck + " --jobs 2 -o " + dir + "/run", &out), 2) << out;
  EXPECT_TRUE(has(out,
                  "cspm run: unknown option '--jobs'. The options of cspm run are: (--set, "
                  "-o/--output, --restart, --threads, --no-progress, -h/--help, --log-level, "
                  "-q/--quiet, -v/--verbose). --jobs is an option of study"))
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/run")) << "the run ran";
  struct Wrong {
    std::string command, option;
  };
  // Each with a valid output folder and --dry-run where they are the subcommand's own, so that
  // a program that took the wrong option would not write elsewhere or run a whole study.
  const std::string run = "run " + kDeck + " -o " + dir + "/run";
  const std::string study = "study " + kStudy + " -o " + dir + "/study --dry-run";
  const std::vector<Wrong> wrong = {{run, "--repeat 2"},
                                    {run, "-j 2"},
                                    {run, "--format text"},
                                    {"check " + kDeck, "--threads 2"},
                                    {"check " + kDeck, "-o " + dir},
                                    {"check " + kDeck, "--no-progress"},
                                    {"bench " + kDeck, "--jobs 2"},
                                    {"bench " + kDeck, "--no-progress"},
                                    {"bench " + kDeck, "-o " + dir},
                                    {study, "--set simulation.t_end=0.01"},
                                    {study, "--threads 2"},
                                    {study, "--repeat 2"},
                                    {"plugins", "--threads 2"},
                                    {"plugins", "--set kernel.type=wendland_c2"},
                                    {"plugins", "--dry-run"},
                                    {"resume " + dir, "-o " + dir},
                                    {"resume " + dir, "--restart " + dir}};
  for (const auto& [command, option] : wrong) {
    const std::string name = command.substr(0, command.find(' '));
    const std::string flag = option.substr(0, option.find(' '));
    EXPECT_EQ(cspm(command + " " + option, &out), 2) << command << " " << option;
    EXPECT_TRUE(has(out, "cspm " + name + ": unknown option '")) << command << " " << option << "\n"
                                                                 << out;
    EXPECT_TRUE(has(out, "The options of cspm " + name + " are: (")) << out;
    EXPECT_FALSE(has(out, "status:")) << out;
  }
  // An option of other subcommands: the message names them.
  EXPECT_EQ(cspm("check " + kDeck + " --threads 2", &out), 2);
  EXPECT_TRUE(has(out, "--threads is an option of run, resume and bench")) << out;
  EXPECT_EQ(cspm(study + " --set a.b=c", &out), 2);
  EXPECT_TRUE(has(out, "--set is an option of run, resume, check and bench")) << out;
  // `run --dry-run` is no dry run: it points to `cspm check`.
  EXPECT_EQ(cspm("run " + kDeck + " --dry-run -o " + dir + "/dry", &out), 2) << out;
  EXPECT_TRUE(has(out, "use `cspm check DECK`")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/dry"));
  // No abbreviations (with guessing, --thread was --threads, and on study --threads was
  // --threads-per-job): a typo is an error with the closest option.
  EXPECT_EQ(cspm("run " + kDeck + " --thread 2 -o " + dir + "/typo", &out), 2) << out;
  EXPECT_TRUE(has(out, "Did you mean '--threads'?")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/typo"));
  // The subcommand's options come after its name; operands are counted.
  EXPECT_EQ(cspm("-q run " + kDeck, &out), 2);
  EXPECT_TRUE(has(out, "come after its name (cspm run --help")) << out;
  EXPECT_EQ(cspm("check " + kDeck + " " + kDeck, &out), 2);
  EXPECT_TRUE(has(out, "cspm check: expected exactly one DECK, got 2")) << out;
  EXPECT_EQ(cspm("run " + kDeck + " --operand " + kDeck, &out), 2) << out;
  EXPECT_EQ(cspm("run " + kDeck + " --threads x", &out), 2);
  EXPECT_TRUE(has(out, "cspm run: the argument ('x') for option '--threads' is invalid")) << out;
  EXPECT_EQ(cspm(study + " --jobs 0", &out), 2);
  EXPECT_TRUE(has(out, "--jobs 0: expected a positive number")) << out;
  EXPECT_EQ(cspm("run " + kDeck + " --log-level loud", &out), 2);
}

// `cspm SUBCOMMAND --help` shows that subcommand's options and the general ones only.
TEST(Cli, SubcommandHelpShowsItsOwnOptions) {
  std::string out;
  EXPECT_EQ(cspm("run --help", &out), 0) << out;
  EXPECT_EQ(out.rfind("Usage: cspm run DECK", 0), 0u) << out;
  for (const char* own : {"--set", "--output", "--threads", "--no-progress", "--log-level"})
    EXPECT_TRUE(has(out, own)) << own << "\n" << out;
  for (const char* other : {"--jobs", "--repeat", "--format", "--dry-run", "--force"})
    EXPECT_FALSE(has(out, other)) << other << "\n" << out;
  EXPECT_EQ(cspm("study " + kStudy + " -h", &out), 0) << out;  // it runs nothing
  EXPECT_TRUE(has(out, "--threads-per-job N") && has(out, "--dry-run")) << out;
  EXPECT_FALSE(has(out, "--set") || has(out, "--repeat")) << out;
  EXPECT_EQ(cspm("plugins --help", &out), 0) << out;
  EXPECT_TRUE(has(out, "--format F") && has(out, "FILE.so")) << out;
  EXPECT_FALSE(has(out, "--threads")) << out;
  EXPECT_EQ(cspm("--help", &out), 0) << out;
  for (const char* command : {"cspm run DECK", "cspm check DECK", "cspm bench DECK",
                              "cspm study STUDY.ini", "cspm plugins [NAME | DECK | FILE.so"})
    EXPECT_TRUE(has(out, command)) << command << "\n" << out;
}

// Every documented option of every subcommand is still taken (docs/user/command-line.md).
TEST(Cli, EveryDocumentedOptionIsTaken) {
  std::string out;
  const std::string dir = test::scratch_dir("cli_options");
  const std::string sets = " --set simulation.t_end=0.002 --set output.times=";
  EXPECT_EQ(cspm("run " + kDeck + sets + " -o " + dir + "/a --threads 1 --no-progress -q", &out), 0)
      << out;
  EXPECT_EQ(cspm("run " + kDeck + sets + " --output " + dir + "/b --log-level warn -v", &out), 0)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/b/final.csv"));
  EXPECT_EQ(cspm("check " + kDeck + sets + " --quiet --verbose", &out), 0) << out;
  EXPECT_EQ(cspm("bench " + kDeck + sets + " --repeat 1 --threads 1 --log-level error", &out), 0)
      << out;
  EXPECT_EQ(cspm("study " + kStudy + " -o " + dir + "/s -j 2 --threads-per-job 1 --dry-run " +
                     "--force --no-charts -q",
                 &out),
            0)
      << out;
  EXPECT_EQ(cspm("study " + kStudy + " --output " + dir + "/s --jobs 1 --dry-run", &out), 0) << out;
  EXPECT_EQ(cspm("plugins cubic_spline --format text -q", &out), 0) << out;
}

// `cspm plugins DECK` loads the deck's [plugins] libraries and lists what they add (not the
// built-in plugins); `cspm plugins FILE.so` lists that library's plugins; a NAME after either is
// described. Before, both were taken for plugin names (unknown: exit 2).
TEST(Cli, PluginsListsWhatADeckOrALibraryAdds) {
  std::string out;
  const std::string dir = test::scratch_dir("cli_plugins_deck");
  const std::string deck = dir + "/with_plugin.ini";
  std::ofstream(deck) << test::read_text(kDeck)
                      << "\n[plugins]\nlibraries = " CSPM_FIXTURE_DIR
                         "/cspm_fixture_extra_kernel.so\n";
  EXPECT_EQ(cspm("plugins " + deck, &out), 0) << out;
  EXPECT_TRUE(has(out, deck + " loads " CSPM_FIXTURE_DIR "/cspm_fixture_extra_kernel.so")) << out;
  EXPECT_TRUE(has(out, "  kernel:\n    fixture_top_hat - Top hat (test fixture)\n")) << out;
  EXPECT_FALSE(has(out, "cubic_spline")) << "built-in plugins listed\n" << out;
  // A NAME the deck's library adds is described; without the deck it is unknown, with a hint.
  EXPECT_EQ(cspm("plugins " + deck + " fixture_top_hat", &out), 0) << out;
  EXPECT_TRUE(has(out, "kernel fixture_top_hat: Top hat (test fixture)")) << out;
  EXPECT_TRUE(has(out, "library: " CSPM_FIXTURE_DIR "/cspm_fixture_extra_kernel.so")) << out;
  EXPECT_EQ(cspm("plugins fixture_top_hat", &out), 2) << out;
  EXPECT_TRUE(has(out, "`cspm plugins DECK NAME`")) << out;
  EXPECT_EQ(cspm("plugins " + deck + " --format markdown", &out), 0) << out;
  EXPECT_EQ(out.rfind("<a id=\"kernel-fixture_top_hat\"></a>\n\n### fixture_top_hat\n", 0), 0u)
      << out;
  // A library file: its own plugins, even one the default folders have loaded.
  EXPECT_EQ(cspm("plugins " CSPM_FIXTURE_DIR "/cspm_fixture_thread_check.so", &out), 0) << out;
  EXPECT_TRUE(has(out,
                  "cspm_fixture_thread_check.so registers:\n  stabilizer:\n"
                  "    fixture_thread_check - "))
      << out;
  EXPECT_FALSE(has(out, "fixture_top_hat") || has(out, "artificial_viscosity")) << out;
  EXPECT_EQ(cspm("plugins " CSPM_BINARY_DIR "/lib/cspm/plugins/cspm_kernels.so", &out), 0) << out;
  EXPECT_TRUE(has(out, "    cubic_spline - ") && has(out, "    wendland_c2 - ")) << out;
  EXPECT_FALSE(has(out, "cell_list")) << out;
  // A deck without [plugins] adds nothing; the XML form is read too.
  EXPECT_EQ(
      cspm("plugins " + std::string(CSPM_SOURCE_DIR) + "/share/decks/shock_tube_1d.xml", &out), 0)
      << out;
  EXPECT_TRUE(has(out, "shock_tube_1d.xml: its [plugins] section loads no library")) << out;
  // Bad input: a missing deck or library, a library with the wrong ABI.
  EXPECT_EQ(cspm("plugins " + dir + "/missing.ini", &out), 2) << out;
  EXPECT_TRUE(has(out, "cannot open the deck")) << out;
  EXPECT_EQ(cspm("plugins " + dir + "/cspm_missing.so", &out), 2) << out;
  EXPECT_TRUE(has(out, "not found")) << out;
  EXPECT_EQ(cspm("plugins " CSPM_FIXTURE_DIR "/cspm_fixture_bad_abi.so", &out), 2) << out;
  EXPECT_TRUE(has(out, "plugin ABI version")) << out;
}

}  // namespace
}  // namespace cspm
