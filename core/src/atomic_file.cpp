// Crash-safe file writing: an unpredictable temporary name created exclusively in the target's
// folder (no symlink followed), every write checked, the size checked, fsync, rename, the folder
// fsynced. Used for every file a run writes: frames, the .pvd, final.csv, summary.json.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cspm/atomic_file.hpp>
#include <cspm/errors.hpp>
#include <cspm_internal/checked_file.hpp>
#include <cstring>
#include <filesystem>
#include <random>

namespace cspm {

namespace fs = std::filesystem;

namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

/// Creates `dir/.NAME.tmp.XXXXXXXXXXXX` (random hex) with O_EXCL | O_NOFOLLOW: a name planted
/// in advance, or a link there, is never written through. Returns its path.
std::string create_temp(const fs::path& target) {
  static thread_local std::mt19937_64 gen{std::random_device{}()};
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  for (int attempt = 0; attempt < 16; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(gen()));
    const fs::path tmp = dir / ("." + target.filename().string() + ".tmp." + suffix);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return tmp.string();
    }
    if (errno != EEXIST)
      throw OutputError("cannot create '" + tmp.string() + "': " + errno_text(errno));
  }
  throw OutputError("cannot create a temporary file next to '" + target.string() + "'");
}

void fsync_dir(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename is done; only its durability is at stake
  (void)::fsync(fd);
  ::close(fd);
}

/// Opens `path` (which must exist and be no link) and fsyncs it; returns its size.
long long sync_existing(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw OutputError(errno_text(errno));
  struct stat st {};
  const bool ok = ::fstat(fd, &st) == 0 && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw OutputError(errno_text(err));
  return static_cast<long long>(st.st_size);
}

}  // namespace

namespace internal {

void write_file_checked(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw OutputError(errno_text(errno));
  const auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    throw OutputError(what + ": " + errno_text(err));
  };
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      fail("write failed after " + std::to_string(content.size() - left) + " of " +
           std::to_string(content.size()) + " bytes");
    }
    p += n;
    left -= std::size_t(n);
  }
  if (::fsync(fd) != 0) fail("fsync failed");
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("fstat failed");
  if (static_cast<unsigned long long>(st.st_size) != content.size()) {
    ::close(fd);
    throw OutputError("holds " + std::to_string(st.st_size) + " bytes after writing " +
                      std::to_string(content.size()));
  }
  if (::close(fd) != 0) throw OutputError("close failed: " + errno_text(errno));
}

}  // namespace internal

namespace {

/// fill(tmp) writes the content to a new exclusive temporary, which is renamed over `path`.
void replace_atomically(const std::string& path,
                        const std::function<void(const std::string&)>& fill) {
  const fs::path target(path);
  std::string tmp;
  try {
    tmp = create_temp(target);
    fill(tmp);
    fs::rename(tmp, target);
  } catch (const std::exception& e) {
    std::error_code ec;
    if (!tmp.empty()) fs::remove(tmp, ec);
    throw OutputError("cannot write '" + path + "': " + e.what());
  }
  fsync_dir(target.parent_path());
}

}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  replace_atomically(path, [&](const std::string& tmp) {
    write(tmp);
    // A writer that wrote nothing failed without saying so (every file cspm writes has content).
    if (sync_existing(tmp) == 0) throw OutputError("nothing was written");
  });
}

void write_text_atomically(const std::string& path, const std::string& content) {
  replace_atomically(path,
                     [&](const std::string& tmp) { internal::write_file_checked(tmp, content); });
}

}  // namespace cspm
