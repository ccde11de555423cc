// What a restart removes from its run folder (core/src/run_folder.hpp, clear_for_restart): the
// frames from the checkpoint's on, in the one-process and the distributed (pieces) forms.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "../../core/src/run_folder.hpp"
#include "support.hpp"

namespace cspm {
namespace {

namespace fs = std::filesystem;

std::set<std::string> names(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(RunFolderRestart, RemovesTheFramesFromTheCheckpointsOnInEveryForm) {
  const std::string dir = test::scratch_dir("run_folder_restart");
  // Frames 0-1 were written before the checkpoint (on 2 ranks, then 1 after a resume in one
  // process), 2-3 after it by a run that was then killed.
  const std::set<std::string> kept = {"particles_00000.pvtu",     "particles_00000_0000.vtu",
                                      "particles_00000_0001.vtu", "particles_00001.vtu",
                                      "walls_00001.vtu",          "particles.pvd",
                                      "checkpoint.cspm",          "run.log",
                                      "particles_notes.vtu"};
  const std::set<std::string> removed = {"particles_00002.pvtu",
                                         "particles_00002_0000.vtu",
                                         "particles_00002_0001.vtu",
                                         "particles_00003.vtu",
                                         "walls_00003.vtu",
                                         "summary.json",
                                         "final.csv",
                                         ".final.csv.tmp.123"};
  for (const auto* set : {&kept, &removed})
    for (const auto& n : *set) std::ofstream(fs::path(dir) / n) << "x";
  EXPECT_NE(clear_for_restart(dir, 2), "");
  EXPECT_EQ(names(dir), kept);
}

}  // namespace
}  // namespace cspm
