// Plugin loader (Boost.DLL): finds plugin libraries, checks their descriptor and registers them.
// Search order: the core's own plugin folder (build tree or install), CSPM_PLUGIN_PATH, the deck.
#pragma once

#include <string>
#include <vector>

namespace cspm {

struct LoadedLibrary {
  std::string path;
  std::string names;
  std::string build_type;
};

class PluginLoader {
 public:
  /// The process-wide loader. Never destroyed: libraries stay loaded for the life of the process,
  /// longer than any object they made.
  static PluginLoader& instance();

  /// <dir of libcspm_core>/cspm/plugins, then each folder of CSPM_PLUGIN_PATH (':'-separated).
  std::vector<std::string> default_dirs() const;
  /// Loads every plugin library (cspm_*.so) of the default folders, then `dirs`, then `files`.
  /// Each folder given must exist; each file must load. Errors are PluginError; with `broken`,
  /// a library of a folder that fails to load is skipped and its error appended there instead
  /// (`cspm plugins` lists what loads and names what does not).
  void load_all(const std::vector<std::string>& dirs = {},
                const std::vector<std::string>& files = {},
                std::vector<std::string>* broken = nullptr);
  /// Loads one library (no-op if already loaded); throws PluginError with the reason.
  void load_file(const std::string& path);
  const std::vector<LoadedLibrary>& libraries() const { return loaded_; }
  /// Folders searched so far (for error messages).
  const std::vector<std::string>& searched() const { return searched_; }

 private:
  PluginLoader() = default;
  void load_dir(const std::string& dir, bool must_exist, std::vector<std::string>* broken);
  std::vector<LoadedLibrary> loaded_;
  std::vector<std::string> searched_;
  std::vector<void*> handles_;  // boost::dll::shared_library*, deliberately never freed
};

}  // namespace cspm
