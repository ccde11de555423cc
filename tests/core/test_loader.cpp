// Tests of the plugin loader and registry (core/src/loader.cpp, registry.cpp): the error
// messages for bad libraries and names, fixtures outside the default folders, the built-ins.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/kernel.hpp>
#include <cspm/registry.hpp>
#include <cspm/version.hpp>
#include <cspm_internal/loader.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "support.hpp"

namespace {

namespace fs = std::filesystem;
using cspm::PluginLoader;
using cspm::Registry;

const std::string kFixtures = CSPM_FIXTURE_DIR;

/// The PluginError message of loading `path`, or "" if it loaded.
std::string load_error(const std::string& path) {
  try {
    PluginLoader::instance().load_file(path);
  } catch (const cspm::PluginError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool is_loaded(const std::string& path) {
  const auto& libs = PluginLoader::instance().libraries();
  const std::string key = fs::weakly_canonical(path).string();
  return std::any_of(libs.begin(), libs.end(), [&](const auto& l) { return l.path == key; });
}

TEST(LoaderErrors, WrongAbiVersionIsRefusedBeforeRegistering) {
  const std::string path = kFixtures + "/cspm_fixture_bad_abi.so";
  ASSERT_TRUE(fs::exists(path)) << path;
  const auto before = Registry::instance().entries().size();
  const std::string msg = load_error(path);
  EXPECT_TRUE(contains(msg, "ABI version 999")) << msg;
  EXPECT_TRUE(contains(msg, "this cspm has ABI version " + std::to_string(CSPM_PLUGIN_ABI_VERSION)))
      << msg;
  EXPECT_TRUE(contains(msg, "cspm_fixture_bad_abi.so")) << msg;
  EXPECT_TRUE(contains(msg, "rebuild it")) << msg;
  EXPECT_EQ(Registry::instance().entries().size(), before);
  EXPECT_FALSE(is_loaded(path));
  // Not remembered as loaded: a second attempt fails the same way.
  EXPECT_TRUE(contains(load_error(path), "ABI version 999"));
}

TEST(LoaderErrors, MissingLibraryIsNotFound) {
  const std::string dir = cspm::test::scratch_dir("loader_missing");
  const std::string path = dir + "/cspm_nonexistent.so";
  const std::string msg = load_error(path);
  EXPECT_TRUE(contains(msg, "not found")) << msg;
  EXPECT_TRUE(contains(msg, "'" + path + "'")) << msg;
  EXPECT_TRUE(contains(msg, "Folders searched")) << msg;
}

TEST(LoaderErrors, MissingFolderIsAnError) {
  const std::string dir = cspm::test::scratch_dir("loader_missing_dir") + "/nowhere";
  try {
    PluginLoader::instance().load_all({dir});
    FAIL() << "expected a PluginError";
  } catch (const cspm::PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "'" + dir + "' does not exist")) << e.what();
  }
}

TEST(LoaderErrors, TextFileIsNotASharedLibrary) {
  const std::string path = cspm::test::scratch_dir("loader_text") + "/cspm_x.so";
  std::ofstream(path) << "this is not an ELF file\n";
  const std::string msg = load_error(path);
  // Probed before dlopen (tests/hostile has the truncated and foreign cases).
  EXPECT_TRUE(contains(msg, "is not an ELF shared library")) << msg;
  EXPECT_TRUE(contains(msg, "cspm_x.so")) << msg;
  EXPECT_FALSE(is_loaded(path));
}

TEST(LoaderErrors, SharedLibraryWithoutDescriptorIsNotAPlugin) {
  // libcspm_core itself: a valid shared library that exports no descriptor.
  const std::string core = boost::dll::symbol_location(cspm::closest_match).string();
  const std::string msg = load_error(core);
  EXPECT_TRUE(contains(msg, "is not a cspm plugin")) << msg;
  EXPECT_TRUE(contains(msg, "CSPM_PLUGIN_LIBRARY")) << msg;
}

TEST(LoaderFixture, ExtraKernelRegistersTopHat) {
  const std::string path = kFixtures + "/cspm_fixture_extra_kernel.so";
  EXPECT_EQ(load_error(path), "");
  EXPECT_TRUE(is_loaded(path));
  EXPECT_EQ(load_error(path), "");  // loading again is a no-op, not a duplicate registration
  const auto names = Registry::instance().names("kernel");
  EXPECT_NE(std::find(names.begin(), names.end(), "fixture_top_hat"), names.end());
  const cspm::PluginEntry* e = Registry::instance().find("kernel", "fixture_top_hat");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->family, "kernel");
  EXPECT_EQ(e->library, fs::weakly_canonical(path).string());
  EXPECT_EQ(e->dimensions(), "1");
  const auto k = Registry::instance().create<cspm::Kernel, 1>(*e, cspm::Params());
  EXPECT_EQ(k->support(), 1.0);
  EXPECT_DOUBLE_EQ(k->w(0.1, 0.5), 1.0);
  // It registers 1D only: asking for 2D names the dimensions it has.
  try {
    Registry::instance().lookup("kernel", "fixture_top_hat", 2, "deck.ini: [kernel] type");
    FAIL() << "expected an InputError";
  } catch (const cspm::InputError& err) {
    EXPECT_TRUE(contains(err.what(), "does not support dimension 2 (it supports: 1)"))
        << err.what();
  }
}

TEST(LoaderFixture, SameNameFromTwoLibrariesIsAnError) {
  EXPECT_EQ(load_error(kFixtures + "/cspm_fixture_extra_kernel.so"), "");
  const std::string copy = cspm::test::scratch_dir("loader_copy") + "/cspm_copy.so";
  fs::copy_file(kFixtures + "/cspm_fixture_extra_kernel.so", copy);
  const std::string msg = load_error(copy);
  EXPECT_TRUE(contains(msg, "kernel 'fixture_top_hat' is already registered by")) << msg;
  EXPECT_TRUE(contains(msg, "cspm_copy.so")) << msg;
  EXPECT_TRUE(contains(msg, "cspm_fixture_extra_kernel.so")) << msg;
}

TEST(LoaderDefaults, BuiltInPluginsAreFound) {
  cspm::test::load_plugins();
  const auto dirs = PluginLoader::instance().default_dirs();
  ASSERT_FALSE(dirs.empty());
  EXPECT_TRUE(contains(dirs[0], "cspm/plugins")) << dirs[0];
  const auto& reg = Registry::instance();
  auto has = [&](const std::string& family, const std::string& name) {
    const auto n = reg.names(family);
    return std::find(n.begin(), n.end(), name) != n.end();
  };
  EXPECT_TRUE(has("kernel", "cubic_spline"));
  EXPECT_TRUE(has("kernel", "wendland_c2"));
  EXPECT_TRUE(has("neighbours", "cell_list"));
  EXPECT_TRUE(has("neighbours", "all_pairs"));
  EXPECT_TRUE(has("eos", "ideal_gas"));
  const auto* e = reg.find("kernel", "cubic_spline");
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(contains(e->library, "cspm_kernels.so")) << e->library;
  EXPECT_TRUE(contains(e->library, "cspm/plugins")) << e->library;
  bool kernels_listed = false;
  for (const auto& lib : PluginLoader::instance().libraries())
    if (contains(lib.path, "cspm_kernels.so")) {
      kernels_listed = true;
      EXPECT_TRUE(contains(lib.names, "kernel/cubic_spline")) << lib.names;
    }
  EXPECT_TRUE(kernels_listed);
}

TEST(LoaderRegistry, UnknownNameListsValidNamesAndClosestMatch) {
  cspm::test::load_plugins();
  try {
    Registry::instance().lookup("kernel", "cubic_splin", 2, "tube.ini:7: [kernel] type");
    FAIL() << "expected an InputError";
  } catch (const cspm::InputError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "tube.ini:7: [kernel] type: unknown kernel 'cubic_splin'")) << msg;
    EXPECT_TRUE(contains(msg, "Valid kernel names are: (")) << msg;
    EXPECT_TRUE(contains(msg, "cubic_spline")) << msg;
    EXPECT_TRUE(contains(msg, "wendland_c2")) << msg;
    EXPECT_TRUE(contains(msg, "Did you mean 'cubic_spline'?")) << msg;
  }
  // Nothing close: no suggestion.
  try {
    Registry::instance().lookup("kernel", "gaussian_xyz", 2, "here");
    FAIL() << "expected an InputError";
  } catch (const cspm::InputError& e) {
    EXPECT_FALSE(contains(e.what(), "Did you mean")) << e.what();
  }
}

}  // namespace
