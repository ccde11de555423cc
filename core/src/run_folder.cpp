// The output folder of one run (run_folder.hpp): an advisory lock held for the run's duration
// (released by the kernel however the process ends, so a killed run never leaves it stale), then
// the earlier run's files removed before this run writes anything.
#include "run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cspm/errors.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace cspm {

namespace fs = std::filesystem;

namespace {

/// The length of a frame's stem ("particles_", "walls_") if `name` is a frame's (.vtu, or the
/// .pvtu of a run on several ranks), else 0.
std::size_t frame_stem(const std::string& name) {
  const fs::path ext = fs::path(name).extension();
  const bool particles = name.rfind("particles_", 0) == 0;
  if (ext == ".pvtu") return particles ? 10 : 0;
  if (ext != ".vtu") return 0;
  return particles ? 10 : name.rfind("walls_", 0) == 0 ? 6 : 0;
}

/// The number NNNNN of a frame particles_NNNNN.vtu or walls_NNNNN.vtu, of a rank's piece
/// particles_NNNNN_RRRR.vtu or of the pieces' particles_NNNNN.pvtu; else -1.
long frame_number(const std::string& name) {
  const std::size_t stem = frame_stem(name);
  std::string digits = stem ? name.substr(stem, name.rfind('.') - stem) : "";
  digits = digits.substr(0, digits.find('_'));
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::stol(digits);
}

/// Whether `name` is a file the shipped postprocessors and motion laws write at a run's end
/// (docs/user/outputs.md); a third-party plugin's own files are not known here.
bool plugin_output(const std::string& name) {
  if (name == "exact.csv" || name == "probes.csv" || name == "wall_pressure.csv") return true;
  const std::string stem = "free_piston_", ext = ".csv";
  return name.size() > stem.size() + ext.size() && name.rfind(stem, 0) == 0 &&
         name.compare(name.size() - ext.size(), ext.size(), ext) == 0;
}

/// An earlier run's file: its summary, final state, the shipped plugins' files, frames, their
/// collection, the walls, its checkpoint, and the temporaries of a killed run (".NAME.tmp.*" of
/// write_atomically, ".NAME.tmpPID" before). For a restart (frames_from >= 0), only the summary,
/// the final state, the plugins' files (written again at the end), the temporaries and the
/// frames numbered frames_from or later.
bool earlier_runs(const std::string& name, long frames_from) {
  if (name == "summary.json" || name == "final.csv" || plugin_output(name)) return true;
  if (name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos) return true;
  if (frames_from >= 0) return frame_number(name) >= frames_from;
  return frame_stem(name) || name == "particles.pvd" || name == "walls.vtu" ||
         name == "walls.pvd" || name == "checkpoint.cspm";
}

/// Removes what earlier_runs names; says what, for the log ("" if nothing).
std::string clear(const std::string& dir, long frames_from) {
  int removed = 0, temps = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!earlier_runs(name, frames_from) || e.is_directory(ec)) continue;
    if (!fs::remove(e.path(), ec) || ec)
      throw OutputError("cannot remove '" + e.path().string() +
                        "' of an earlier run: " + ec.message());
    ++(name[0] == '.' ? temps : removed);
  }
  std::string cleared;
  if (removed)
    cleared =
        std::to_string(removed) +
        (frames_from >= 0 ? " file(s) written after the checkpoint (summary, final state, frames)"
                          : " file(s) of an earlier run (summary, final state, frames)");
  if (temps)
    cleared += (cleared.empty() ? "" : " and ") + std::to_string(temps) +
               " temporary file(s) of a killed run";
  return cleared;
}

}  // namespace

RunFolder::RunFolder(const std::string& dir, bool restart) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw OutputError("cannot create the output folder '" + dir +
                      "': " + (ec ? ec.message() : std::string("a file of that name exists")));
  const std::string lock = (fs::path(dir) / ".cspm.lock").string();
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError("cannot open the lock file '" + lock + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    std::ifstream(lock) >> holder;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError("output folder '" + dir + "' is in use by another cspm run" +
                       (holder.empty() ? "" : " (process " + holder + ")") +
                       ", which holds its lock file " + lock +
                       "; a folder holds one run: choose another with -o DIR or wait for it");
    throw OutputError("cannot lock '" + lock + "': " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::write(fd_, pid.data(), pid.size());
  if (!restart) cleared_ = clear(dir, -1);
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (removing it would race)
}

std::string clear_for_restart(const std::string& dir, std::size_t first_frame) {
  return clear(dir, long(first_frame));
}

}  // namespace cspm
