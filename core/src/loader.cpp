// Plugin loader: Boost.DLL opens each library, the plain-C descriptor is checked (ABI, core
// version, build flavour) before the library registers any C++ object.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/plugin.hpp>
#include <cspm_internal/loader.hpp>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace cspm {

namespace fs = std::filesystem;

PluginLoader& PluginLoader::instance() {
  static PluginLoader* l = new PluginLoader();  // never destroyed: libraries stay loaded
  return *l;
}

std::vector<std::string> PluginLoader::default_dirs() const {
  std::vector<std::string> dirs;
  std::error_code ec;
  fs::path core = boost::dll::this_line_location().parent_path().string();
  if (const fs::path c = fs::weakly_canonical(core, ec); !ec) core = c;
  dirs.push_back((core / CSPM_PLUGIN_SUBDIR).string());
  if (const char* env = std::getenv("CSPM_PLUGIN_PATH")) {
    std::string s = env, item;
    for (char c : s + ':') {
      if (c != ':') {
        item += c;
      } else if (!item.empty()) {
        dirs.push_back(item);
        item.clear();
      }
    }
  }
  return dirs;
}

void PluginLoader::load_all(const std::vector<std::string>& dirs,
                            const std::vector<std::string>& files) {
  const auto defaults = default_dirs();
  for (std::size_t k = 0; k < defaults.size(); ++k) load_dir(defaults[k], k > 0);
  for (const auto& d : dirs) load_dir(d, true);
  for (const auto& f : files) load_file(f);
}

void PluginLoader::load_dir(const std::string& dir, bool must_exist) {
  if (std::find(searched_.begin(), searched_.end(), dir) == searched_.end())
    searched_.push_back(dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (must_exist) throw PluginError("plugin folder '" + dir + "' does not exist");
    spdlog::debug("plugin folder {} does not exist", dir);
    return;
  }
  std::set<std::string> found;  // sorted: loading order does not depend on the file system
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("cspm_", 0) == 0 && entry.path().extension() == ".so")
      found.insert(entry.path().string());
  }
  for (const auto& f : found) load_file(f);
}

void PluginLoader::load_file(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  for (const auto& l : loaded_)
    if (l.path == key) return;
  if (!fs::exists(key)) {
    throw PluginError("plugin library '" + path + "' not found. Folders searched for plugins: (" +
                      [&] {
                        std::string s;
                        for (std::size_t i = 0; i < searched_.size(); ++i)
                          s += (i ? ", " : "") + searched_[i];
                        return s;
                      }() +
                      ")");
  }
  auto* lib = new boost::dll::shared_library();
  try {
    lib->load(key, boost::dll::load_mode::rtld_now);
  } catch (const std::exception& e) {
    delete lib;
    throw PluginError("cannot load plugin library '" + key + "': " + e.what());
  }
  if (!lib->has("cspm_plugin_descriptor_v1")) {
    delete lib;
    throw PluginError("'" + key +
                      "' is not a cspm plugin: it does not export cspm_plugin_descriptor_v1 "
                      "(define it with CSPM_PLUGIN_LIBRARY)");
  }
  const auto* d = lib->get<const cspm_plugin_descriptor*()>("cspm_plugin_descriptor_v1")();
  const std::string core_version = CSPM_VERSION;
  auto fail = [&](const std::string& what) {
    delete lib;
    throw PluginError("plugin library '" + key + "' " + what +
                      "; rebuild it against this cspm (" CSPM_VERSION ")");
  };
  if (d->abi_version != CSPM_PLUGIN_ABI_VERSION)
    fail("was built for plugin ABI version " + std::to_string(d->abi_version) +
         " but this cspm has ABI version " + std::to_string(CSPM_PLUGIN_ABI_VERSION));
  // Same major.minor: interfaces may only change with the minor version.
  const std::string theirs = d->core_version ? d->core_version : "";
  if (theirs.substr(0, theirs.rfind('.')) != core_version.substr(0, core_version.rfind('.')))
    fail("was built against cspm " + theirs);
  if (std::string(d->build_flavour ? d->build_flavour : "") != CSPM_BUILD_FLAVOUR)
    fail(std::string("has build flavour '") + (d->build_flavour ? d->build_flavour : "") +
         "' but this cspm is '" CSPM_BUILD_FLAVOUR "'");
  handles_.push_back(lib);
  Registry& reg = Registry::instance();
  reg.current_library = key;
  try {
    d->register_plugins(&reg);
  } catch (...) {
    reg.current_library.clear();
    throw;
  }
  reg.current_library.clear();
  // The descriptor's names must be exactly what the library registered.
  std::set<std::string> declared, registered;
  for (const auto& n : split_list(d->names ? d->names : "")) declared.insert(n);
  for (const auto* e : reg.entries())
    if (e->library == key) registered.insert(e->family + "/" + e->name);
  if (declared != registered) {
    std::vector<std::string> diff;
    std::set_symmetric_difference(declared.begin(), declared.end(), registered.begin(),
                                  registered.end(), std::back_inserter(diff));
    throw PluginError(
        "plugin library '" + key + "' declares (" +
        join(std::vector<std::string>(declared.begin(), declared.end())) + ") but registers (" +
        join(std::vector<std::string>(registered.begin(), registered.end())) +
        "); its descriptor does not list its CSPM_REGISTER_PLUGIN lines (differing: " + join(diff) +
        ")");
  }
  loaded_.push_back({key, d->names ? d->names : "", d->build_type ? d->build_type : ""});
  spdlog::debug("loaded plugin library {} ({})", key, loaded_.back().names);
}

}  // namespace cspm
