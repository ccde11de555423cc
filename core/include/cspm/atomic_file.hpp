// Crash-safe file writing: content goes to an unpredictable temporary name created exclusively in
// the same folder, is fsynced and renamed over the target only when complete and checked, so a
// killed run or a full disk never leaves a half-written file under the target's name.
#pragma once

#include <functional>
#include <string>

namespace cspm {

/// Calls write(tmp_path) to fill the (already created, empty) temporary file, fsyncs it, and
/// renames it to path. Throws cspm::OutputError naming the file on failure, or when write left
/// the file empty (and removes the temporary).
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// Same for text content; every write, the fsync and the written size are checked.
void write_text_atomically(const std::string& path, const std::string& content);

}  // namespace cspm
