// Crash-safe file writing: content goes to a temporary name in the same folder and is renamed
// over the target only when complete, so a killed run never leaves a half-written file.
#pragma once

#include <functional>
#include <string>

namespace cspm {

/// Calls write(tmp_path) to produce the file, then renames tmp_path to path. Throws
/// std::runtime_error naming the file on failure (and removes the temporary).
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// Same for text content.
void write_text_atomically(const std::string& path, const std::string& content);

}  // namespace cspm
