// Crash-safe file writing by temporary file and rename (POSIX rename is atomic in one folder).
// Used for every file a run writes: frames, the .pvd, final.csv, summary.json.
#include <unistd.h>

#include <cspm/atomic_file.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cspm {

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    write(tmp.string());
    fs::rename(tmp, target);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
}

void write_text_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) throw std::runtime_error("write failed (disk full or no permission?)");
  });
}

}  // namespace cspm
