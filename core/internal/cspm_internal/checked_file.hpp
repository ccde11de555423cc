// Writing a whole file with every write(2), the fsync and the final size checked: a full disk
// or a quota is an error here, never a short file that looks complete.
#pragma once

#include <string>

namespace cspm::internal {

/// Replaces the content of the existing regular file `path` (no symlink followed) with
/// `content`, fsyncs it and checks its size; throws cspm::OutputError with the cause.
void write_file_checked(const std::string& path, const std::string& content);

}  // namespace cspm::internal
