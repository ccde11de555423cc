// Points in a postprocessor's parameters: "x[,y[,z]]" words separated by spaces (the probes'
// points and lines, the void probe's points), with errors naming the section, key and word.
#pragma once

#include <cctype>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/types.hpp>
#include <cstdlib>
#include <string>
#include <vector>

namespace cspm {

/// The words of `text` between white space and ';' (a ';' after a space starts an INI comment,
/// so the deck may only have one right after a word).
inline std::vector<std::string> point_words(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text + ' ') {
    if (c == ';' || std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

/// A point "x[,y[,z]]" with exactly Dim finite coordinates; `section` and `key` name where it
/// was given ("[postprocessor.probes]", "points") in the error.
template <int Dim>
Vec<Dim> parse_point(const std::string& word, const std::string& section, const std::string& key) {
  std::vector<std::string> parts(1);
  for (char c : word) {
    if (c == ',')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  if (int(parts.size()) != Dim)
    throw InputError(section + " " + key + ": '" + word + "' has " + std::to_string(parts.size()) +
                     " coordinate(s); a point in " + std::to_string(Dim) + "D has " +
                     std::to_string(Dim) + " (" +
                     std::string("x,y,z").substr(0, std::size_t(2 * Dim - 1)) + ")");
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d) {
    const std::string& s = parts[std::size_t(d)];
    char* end = nullptr;
    x[d] = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(x[d]))
      throw InputError(section + " " + key + ": '" + s + "' in '" + word +
                       "' is not a finite real number");
  }
  return x;
}

}  // namespace cspm
