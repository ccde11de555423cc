// The command line: help, version, plugins listing, check, and the distinct exit codes
// (0 completed, 1 internal, 2 bad input, 3 unstable) of docs/user/command-line.md.
#include <gtest/gtest.h>

#include <cspm/registry.hpp>

#include "support.hpp"

namespace cspm {
namespace {

int cspm(const std::string& args, std::string* out) {
  return test::run_command(std::string(CSPM_PROGRAM) + " " + args, out);
}

const std::string kDeck = std::string(CSPM_SOURCE_DIR) + "/share/decks/shock_tube_1d.ini";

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

TEST(Cli, InternalErrorHasItsOwnCode) {
  std::string out;
  // An output folder that cannot be created (a file is in the way) is an environment failure.
  const std::string dir = test::scratch_dir("cli_internal");
  test::run_command("touch " + dir + "/file");
  EXPECT_EQ(cspm("run " + kDeck + " -q --no-progress -o " + dir + "/file/sub", &out), 1) << out;
  EXPECT_NE(out.find("internal error"), std::string::npos) << out;
}

TEST(Cli, RunPrintsWhereTheOutputWentAndTheError) {
  std::string out;
  const std::string dir = test::scratch_dir("cli_run");
  EXPECT_EQ(cspm("run " + kDeck + " -o " + dir, &out), 0) << out;
  EXPECT_NE(out.find("output: " + dir), std::string::npos) << out;
  EXPECT_NE(out.find("mean |error| against the exact solution"), std::string::npos) << out;
  EXPECT_NE(out.find("step 400"), std::string::npos) << out;  // plain progress lines
}

}  // namespace
}  // namespace cspm
