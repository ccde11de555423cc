// The input deck: an INI or XML file read into one Boost property tree, with --set overrides.
// Every error names the file, the [section] key, the line where known, and what was expected.
#pragma once

#include <boost/property_tree/ptree.hpp>
#include <cspm/params.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cspm {

class Deck {
 public:
  /// Reads `path` (.ini or .xml by extension) and applies overrides "section.key=value"
  /// ("section.key=" removes the key, so its default applies).
  static Deck load(const std::string& path, const std::vector<std::string>& overrides = {});
  /// Builds a deck from INI text (tests, generated decks); `name` stands for the file name.
  static Deck from_ini_text(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides = {});

  const std::string& path() const { return path_; }
  /// The overrides it was loaded with, in order (a checkpoint keeps them for `cspm resume`).
  const std::vector<std::string>& overrides() const { return overrides_; }
  bool has_section(const std::string& section) const;
  bool has(const std::string& section, const std::string& key) const;
  /// Raw text of a key, if present.
  std::optional<std::string> raw(const std::string& section, const std::string& key) const;
  /// Keys of a section in file order.
  std::vector<std::string> keys(const std::string& section) const;
  std::vector<std::string> sections() const;

  /// "file:line: [section] key" (or "file: [section] key" when the line is unknown).
  std::string where(const std::string& section, const std::string& key = "") const;

  /// Validates the keys of `section` against `specs` (plus `extra_keys`, e.g. "type") and parses
  /// them. Unknown keys, bad types or ranges and missing required keys throw InputError.
  Params params(const std::string& section, const ParamList& specs,
                const std::set<std::string>& extra_keys = {}) const;

  /// Throws InputError for the first section not in `known` (with the closest match).
  void check_sections(const std::set<std::string>& known) const;

  /// The whole tree as "section.key = value" lines (for summary.json and the log).
  std::map<std::string, std::string> flat() const;

 private:
  std::string path_;
  boost::property_tree::ptree tree_;               // section -> key -> value
  std::map<std::string, int> lines_;               // "section\x1fkey" -> line (0: unknown)
  std::map<std::string, std::string> overridden_;  // keys set on the command line
  std::vector<std::string> overrides_;
  void apply_overrides(const std::vector<std::string>& overrides);
  const boost::property_tree::ptree* section_tree(const std::string& section) const;
};

/// Levenshtein-closest of `candidates` to `word`, or "" if none is reasonably close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c"
std::string join(const std::vector<std::string>& items, const std::string& sep = ", ");
/// Splits on commas and/or whitespace, dropping empty items.
std::vector<std::string> split_list(const std::string& text);

}  // namespace cspm
