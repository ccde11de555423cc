// A run folder that tells its story (issue 32): run.log at info level whatever the terminal's,
// summary.json's run (command, version, date, host, threads, the resolved deck, typed), particle
// ids in final.csv and every frame, and [output] fields choosing the frames' point data.
#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cspm/version.hpp>
#include <cspm_internal/json_text.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace fs = std::filesystem;
using internal::OrderedJson;

const std::string kDecks = std::string(CSPM_SOURCE_DIR) + "/share/decks/";

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

/// The rows of a CSV file with a header, as text cells by column name.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    auto& row = rows.emplace_back();
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ',');) row[k < header.size() ? header[k++] : "?"] = c;
  }
  return rows;
}

vtkUnstructuredGrid* read_frame(vtkXMLUnstructuredGridReader* reader, const std::string& path) {
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

// The acceptance test of the issue: the folder holds run.log, summary.json says what made it,
// final.csv and the frames carry ids, and an id follows one particle through the frames.
TEST(RunFolder, TellsItsStory) {
  const std::string dir = test::scratch_dir("run_folder");
  const std::string args = " run " + kDecks + "shock_tube_1d.ini -o " + dir +
                           " --no-progress -q --threads 2 --set simulation.t_end=0.02"
                           " --set output.times=0.01";
  std::string terminal;
  ASSERT_EQ(test::run_command(std::string(CSPM_PROGRAM) + args, &terminal), 0) << terminal;

  // run.log: at info level although the terminal (-q) showed warnings only.
  const std::string log = test::read_text(dir + "/run.log");
  EXPECT_FALSE(has(terminal, "running 400 particles")) << terminal;
  EXPECT_TRUE(has(log, " info running 400 particles in 1D to t = 0.02 (2 threads)")) << log;
  EXPECT_TRUE(has(log, "info cspm " CSPM_VERSION " (plugin ABI ")) << log;
  EXPECT_TRUE(has(log, "info command: " + std::string(CSPM_PROGRAM) + " run ")) << log;
  EXPECT_TRUE(has(log, "info status: completed, 40 steps, t = 0.02")) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z info)")))
      << log;

  // summary.json: its keys as before, then run, every value with its type.
  const OrderedJson s = internal::read_json_file(dir + "/summary.json");
  EXPECT_EQ(s.at("status"), "completed");
  EXPECT_EQ(s.at("cspm_version"), CSPM_VERSION);
  ASSERT_TRUE(s.contains("run")) << s.dump(2);
  const OrderedJson& run = s.at("run");
  ASSERT_TRUE(run.at("command").is_array());
  std::vector<std::string> argv = {CSPM_PROGRAM};
  std::stringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  EXPECT_EQ(run.at("command").get<std::vector<std::string>>(), argv);
  EXPECT_EQ(run.at("version"), CSPM_VERSION);
  EXPECT_EQ(run.at("plugin_abi"), CSPM_PLUGIN_ABI_VERSION);
  EXPECT_EQ(run.at("build"), CSPM_BUILD_FLAVOUR);
  EXPECT_TRUE(std::regex_match(run.at("date").get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << run.at("date");
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(run.at("host"), std::string(host));
  EXPECT_TRUE(run.at("threads").is_number_integer());
  EXPECT_EQ(run.at("threads"), 2);
  EXPECT_EQ(s.at("threads"), 2);
  // The resolved deck: the --set value, the defaults the deck left out, typed.
  const OrderedJson& deck = run.at("deck");
  EXPECT_TRUE(deck.at("simulation").at("t_end").is_number_float());
  EXPECT_EQ(deck.at("simulation").at("t_end"), 0.02);
  EXPECT_EQ(deck.at("simulation").at("max_steps"), 100000000);  // a default
  EXPECT_TRUE(deck.at("simulation").at("cfl").is_null());       // optional, not given
  EXPECT_EQ(deck.at("output").at("times"), std::vector<double>{0.01});
  EXPECT_EQ(deck.at("output").at("frames"), true);
  EXPECT_EQ(deck.at("output").at("fields"), std::vector<std::string>{"all"});
  EXPECT_EQ(deck.at("kernel").at("type"), "cubic_spline");
  EXPECT_EQ(deck.at("eos").at("gamma"), 1.4);
  EXPECT_EQ(deck.at("stabilizers").at("list"),
            (std::vector<std::string>{"initial_smoothing", "artificial_viscosity"}));
  EXPECT_EQ(deck.at("stabilizer.artificial_viscosity").at("alpha"), 1.0);
  // The scene's default list of postprocessors, as the run used it.
  EXPECT_EQ(deck.at("postprocessors").at("list").size(), 4u);
  EXPECT_TRUE(deck.contains("postprocessor.exact_riemann"));
  // The text is nlohmann's layout of what it reads (a real keeps its '.0').
  const std::string text = test::read_text(dir + "/summary.json");
  EXPECT_EQ(internal::json_text(s), text);
  EXPECT_TRUE(has(text, "\"relative_drift\": 0.0\n")) << text;  // the mass's: exactly 0

  // final.csv: id last, every particle once.
  const auto rows = read_csv(dir + "/final.csv");
  ASSERT_EQ(rows.size(), 400u);
  EXPECT_EQ(test::read_text(dir + "/final.csv").substr(0, 19), "x,vx,rho,p,u,h,m,id");
  std::map<long, std::size_t> row_of;
  for (std::size_t r = 0; r < rows.size(); ++r) row_of[std::stol(rows[r].at("id"))] = r;
  ASSERT_EQ(row_of.size(), 400u);
  EXPECT_EQ(row_of.begin()->first, 0);
  EXPECT_EQ(row_of.rbegin()->first, 399);

  // Every frame has the ids; the last one's particle k is final.csv's row with id k.
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  for (const char* frame : {"particles_00000.vtu", "particles_00001.vtu", "particles_00002.vtu"}) {
    vtkUnstructuredGrid* g = read_frame(reader, dir + "/" + frame);
    vtkDataArray* id = g->GetPointData()->GetArray("id");
    ASSERT_NE(id, nullptr) << frame;
    ASSERT_EQ(id->GetNumberOfTuples(), 400) << frame;
    for (vtkIdType i = 0; i < 400; ++i) ASSERT_EQ(id->GetComponent(i, 0), double(i)) << frame;
  }
  vtkUnstructuredGrid* last = read_frame(reader, dir + "/particles_00002.vtu");
  vtkDataArray* id = last->GetPointData()->GetArray("id");
  int bad = 0;
  for (vtkIdType i = 0; i < 400; ++i) {
    const auto& row = rows[row_of.at(long(id->GetComponent(i, 0)))];
    bad += last->GetPoint(i)[0] != std::stod(row.at("x"));
  }
  EXPECT_EQ(bad, 0);
}

// [output] fields: only the fields named in the frames; final.csv keeps every column.
TEST(RunFolder, OutputFieldsChooseTheFramesPointData) {
  const std::string dir = test::scratch_dir("run_fields");
  std::string out;
  ASSERT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " run " + kDecks +
                                  "shock_tube_1d.ini -o " + dir +
                                  " --no-progress -q --set simulation.t_end=0.005"
                                  " --set output.times= --set 'output.fields=p id'",
                              &out),
            0)
      << out;
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  for (const char* frame : {"particles_00000.vtu", "particles_00001.vtu"}) {
    vtkPointData* pd = read_frame(reader, dir + "/" + frame)->GetPointData();
    std::vector<std::string> names;
    for (int k = 0; k < pd->GetNumberOfArrays(); ++k) names.push_back(pd->GetArrayName(k));
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"id", "p"})) << frame;
  }
  EXPECT_EQ(read_csv(dir + "/final.csv").front().size(), 8u);  // x vx rho p u h m id
}

// An unknown name is an error naming the file and line, the valid names and the closest one.
TEST(RunFolder, UnknownOutputFieldNamesFileLineValidNamesAndClosest) {
  const std::string dir = test::scratch_dir("run_fields_bad");
  const std::string deck = dir + "/tube.ini";
  const std::string text = test::read_text(kDecks + "shock_tube_1d.ini");
  std::ofstream(deck) << text << "fields = p rhoo id\n";  // in [output], the deck's last section
  const int line = int(std::count(text.begin(), text.end(), '\n')) + 1;
  std::string out;
  EXPECT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " check " + deck, &out), 2) << out;
  EXPECT_TRUE(has(out, deck + ":" + std::to_string(line) + ": [output] fields")) << out;
  EXPECT_TRUE(has(out, "'rhoo' is not a valid choice (did you mean 'rho'?)")) << out;
  EXPECT_TRUE(has(out, "velocity, rho, p, u, h, m, c, flags, id, extra, all")) << out;
}

// A run stopped by a signal keeps what it had logged: each line is flushed when logged.
TEST(RunFolder, KilledRunKeepsItsLog) {
  const std::string dir = test::scratch_dir("run_killed_log");
  // Killed once the log says the run started (however slow the machine), at most after 60 s.
  test::run_then_kill(std::string(CSPM_PROGRAM) + " run " + kDecks + "shock_tube_1d.ini -o " + dir +
                          " --no-progress -q --threads 1 --set simulation.t_end=1000"
                          " --set output.frames=false --set scene.particles=3200,800"
                          " --set simulation.dt=0.00004",
                      "grep -qs 'running 4000 particles' " + dir + "/run.log", 0.2);
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));  // killed, not finished
  const std::string log = test::read_text(dir + "/run.log");
  EXPECT_TRUE(has(log, "running 4000 particles")) << log;
  EXPECT_FALSE(has(log, "status:")) << log;
}

}  // namespace
}  // namespace cspm
