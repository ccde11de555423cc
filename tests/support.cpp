// Test support: plugin loading, running the cspm program, scratch folders.
// The scratch space is <build>/tests/scratch, recreated per test that asks for it.
#include "support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cspm_internal/loader.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cspm::test {

void load_plugins() {
  static const bool loaded = [] {
    PluginLoader::instance().load_all();
    return true;
  }();
  (void)loaded;
}

int run_command(const std::string& cmd, std::string* output) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void run_then_kill(const std::string& cmd, const std::string& ready, double after) {
  run_command("(" + cmd + " & pid=$!; for i in $(seq 1200); do " + ready +
              " && break; sleep 0.05; done; sleep " + std::to_string(after) +
              "; kill -KILL $pid; wait $pid) 2>/dev/null");
}

std::string scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  // Under the running test's own name: ctest -j runs tests of one binary in parallel.
  fs::path dir = fs::path(CSPM_BINARY_DIR) / "tests" / "scratch";
  if (const auto* info = testing::UnitTest::GetInstance()->current_test_info())
    dir = dir / info->test_suite_name() / info->name();
  dir /= name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::vector<std::vector<double>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    rows.emplace_back();
    for (std::string c; std::getline(s, c, ',');)
      rows.back().push_back(std::strtod(c.c_str(), nullptr));
  }
  return rows;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cspm::test
