// Plugin loader: Boost.DLL opens each library, the plain-C descriptor is checked (ABI, core
// version, build flavour) before the library registers any C++ object.
#include <elf.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/plugin.hpp>
#include <cspm_internal/loader.hpp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace cspm {

namespace fs = std::filesystem;

namespace {

/// The ELF class and machine of this program: a plugin must have the same.
#if defined(__x86_64__)
constexpr std::uint16_t kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr std::uint16_t kMachine = EM_AARCH64;
#else
constexpr std::uint16_t kMachine = 0;  // not checked
#endif

/// Checks a library file before dlopen maps it: a regular file, an ELF shared object of this
/// class and machine, whose program and section headers lie inside the file. A truncated
/// library would be mapped, and the first access past its end is a SIGBUS in the loader.
void probe_library(const std::string& path) {
  const auto fail = [&](const std::string& what) {
    throw PluginError("plugin library '" + path + "' " + what);
  };
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::is_regular_file(status)) fail("is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) fail("cannot be read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  Elf64_Ehdr h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h) ||
      std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    fail("is not an ELF shared library (" + std::to_string(size) + " bytes" +
         (size < sizeof h ? ", shorter than an ELF header" : ", no ELF magic") + ")");
  if (h.e_ident[EI_CLASS] != ELFCLASS64)
    fail("is a " + std::string(h.e_ident[EI_CLASS] == ELFCLASS32 ? "32" : "non-64") +
         "-bit ELF file; this cspm is 64-bit");
  if (h.e_ident[EI_DATA] != ELFDATA2LSB) fail("is a big-endian ELF file; this machine is not");
  if (kMachine && h.e_machine != kMachine)
    fail("is built for another machine (ELF machine " + std::to_string(h.e_machine) +
         ", this one is " + std::to_string(kMachine) + ")");
  if (h.e_type != ET_DYN)
    fail("is an ELF file but no shared library (ELF type " + std::to_string(h.e_type) + ")");
  const auto ends = [&](std::uint64_t off, std::uint64_t n, std::uint64_t each) {
    return n == 0 || (off <= size && each != 0 && n <= (size - off) / each);
  };
  if (!ends(h.e_phoff, h.e_phnum, h.e_phentsize) || !ends(h.e_shoff, h.e_shnum, h.e_shentsize))
    fail("is truncated: its ELF headers reach beyond its " + std::to_string(size) + " bytes");
  if (h.e_phnum && h.e_phentsize != sizeof(Elf64_Phdr))
    fail("is no valid ELF file (program header size " + std::to_string(h.e_phentsize) + ")");
  // Each loaded segment's file bytes must be in the file (what dlopen maps).
  in.seekg(std::streamoff(h.e_phoff));
  for (int k = 0; k < h.e_phnum; ++k) {
    Elf64_Phdr ph{};
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) fail("is truncated (program headers)");
    if (ph.p_type == PT_LOAD && (ph.p_offset > size || ph.p_filesz > size - ph.p_offset))
      fail("is truncated: a segment reaches byte " + std::to_string(ph.p_offset + ph.p_filesz) +
           " of a file of " + std::to_string(size));
  }
}

}  // namespace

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
                            const std::vector<std::string>& files,
                            std::vector<std::string>* broken) {
  const auto defaults = default_dirs();
  for (std::size_t k = 0; k < defaults.size(); ++k) load_dir(defaults[k], k > 0, broken);
  for (const auto& d : dirs) load_dir(d, true, broken);
  for (const auto& f : files) load_file(f);
}

void PluginLoader::load_dir(const std::string& dir, bool must_exist,
                            std::vector<std::string>* broken) {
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
  for (const auto& f : found) {
    try {
      load_file(f);
    } catch (const PluginError& e) {
      if (!broken) throw;
      broken->push_back(e.what());
    }
  }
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
  probe_library(key);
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
  if (!d) fail("returns no descriptor (cspm_plugin_descriptor_v1 gave a null pointer)");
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
  if (!d->register_plugins) fail("has no register function in its descriptor");
  handles_.push_back(lib);
  Registry& reg = Registry::instance();
  reg.current_library = key;
  try {
    d->register_plugins(&reg);
  } catch (const PluginError&) {
    reg.current_library.clear();
    throw;
  } catch (const std::exception& e) {
    reg.current_library.clear();
    throw PluginError("plugin library '" + key + "' failed to register its plugins: " + e.what());
  } catch (...) {
    reg.current_library.clear();
    throw PluginError("plugin library '" + key +
                      "' failed to register its plugins with an exception that is no "
                      "std::exception");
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
