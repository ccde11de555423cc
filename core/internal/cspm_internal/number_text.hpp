// Decimal text of doubles for the output files (final.csv, summary.json):
// the shortest text that reads back to the same value, from std::to_chars (cheaper than %.17g).
#pragma once

#include <charconv>
#include <string>

namespace cspm {

/// Appends the shortest text that reads back to v exactly ("0.1", not "0.10000000000000001").
inline void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace cspm
