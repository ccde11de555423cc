// Input deck: a line-aware INI reader, the XML reader of Boost.PropertyTree, --set overrides
// and the checks that turn any typo into an error naming file, line, key and valid choices.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <boost/property_tree/xml_parser.hpp>
#include <cerrno>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cspm {

namespace pt = boost::property_tree;

namespace {

/// The largest deck read: shipped decks are a few kB, a generated one with long lists a few MB.
constexpr long kMaxDeckBytes = 16L << 20;

pt::ptree::path_type path_of(const std::string& s) {
  return pt::ptree::path_type(s, '\x1f');
}
std::string line_key(const std::string& section, const std::string& key) {
  return section + '\x1f' + key;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

/// Reads a deck: a regular file only, opened without blocking (a FIFO or a device never holds
/// the command up, /dev/zero is no endless deck), of at most kMaxDeckBytes.
std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(path + ": cannot open the deck: " + std::strerror(err) +
                     (err == ENOENT ? " (does the file exist?)" : ""));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": not a regular file (" +
                     (S_ISDIR(st.st_mode)                          ? "a folder"
                      : S_ISFIFO(st.st_mode)                       ? "a FIFO"
                      : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                      : S_ISSOCK(st.st_mode)                       ? "a socket"
                                                                   : "not a file") +
                     "); a deck is an .ini or .xml file");
  }
  if (st.st_size > kMaxDeckBytes) {
    ::close(fd);
    throw InputError(path + ": " + std::to_string(st.st_size) +
                     " bytes, more than a deck may hold (" + std::to_string(kMaxDeckBytes >> 20) +
                     " MiB); is it the right file?");
  }
  std::string text(std::size_t(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += std::size_t(n);
  }
  ::close(fd);
  text.resize(got);
  // A UTF-8 byte-order mark (some Windows editors write one) is no part of the deck.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  if (text.find('\0') != std::string::npos)
    throw InputError(
        path + ":" +
        std::to_string(1 + std::count(text.begin(), text.begin() + long(text.find('\0')), '\n')) +
        ": a NUL byte: a deck is a text file (.ini or .xml)");
  return text;
}

/// Checks the element structure of XML text before the parser sees it: at most kMaxDepth levels
/// (the parser recurses per level, and thousands of them overflow the stack), and every closing
/// tag the one of the element it closes (the parser does not compare their names, so a typo
/// there passed unnoticed).
void check_xml_structure(const std::string& text, const std::string& path) {
  constexpr std::size_t kMaxDepth = 32;
  std::vector<std::pair<std::string, int>> open;  // element name, line
  int line = 1;
  const auto at = [&](int l) { return path + ":" + std::to_string(l) + ": "; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<' || i + 1 == text.size()) continue;
    const char next = text[i + 1];
    if (next == '!' || next == '?') {  // comments, CDATA, declarations: skipped whole
      const char* end = text.compare(i, 4, "<!--") == 0        ? "-->"
                        : text.compare(i, 9, "<![CDATA[") == 0 ? "]]>"
                                                               : ">";
      const auto e = text.find(end, i);
      if (e == std::string::npos) return;  // the parser reports it
      line += int(std::count(text.begin() + long(i), text.begin() + long(e), '\n'));
      i = e;
      continue;
    }
    const auto gt = text.find('>', i);
    if (gt == std::string::npos) return;
    const bool closing = next == '/';
    std::size_t b = i + (closing ? 2 : 1), e = b;
    while (e < gt && !std::isspace(static_cast<unsigned char>(text[e])) && text[e] != '/') ++e;
    const std::string name = text.substr(b, e - b);
    if (closing) {
      if (open.empty())
        throw InputError(at(line) + "the closing tag </" + name + "> closes nothing");
      if (open.back().first != name)
        throw InputError(at(line) + "the closing tag </" + name + "> does not match <" +
                         open.back().first + "> (line " + std::to_string(open.back().second) + ")");
      open.pop_back();
    } else if (text[gt - 1] != '/') {
      open.emplace_back(name, line);
      if (open.size() > kMaxDepth)
        throw InputError(at(line) + "XML nested more than " + std::to_string(kMaxDepth) +
                         " levels deep; a deck is <cspm>, its sections and their keys");
    }
    line += int(std::count(text.begin() + long(i), text.begin() + long(gt), '\n'));
    i = gt;
  }
  if (!open.empty())
    throw InputError(at(open.back().second) + "<" + open.back().first + "> (line " +
                     std::to_string(open.back().second) + ") is never closed");
}

/// Records the lines of sections (depth 1 under the root) and keys (depth 2) in XML text.
void scan_xml_lines(const std::string& text, std::map<std::string, int>& lines) {
  std::vector<std::string> stack;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<') continue;
    if (text.compare(i, 4, "<!--") == 0) {
      const auto e = text.find("-->", i);
      if (e == std::string::npos) return;
      line += int(std::count(text.begin() + long(i), text.begin() + long(e), '\n'));
      i = e;
      continue;
    }
    if (i + 1 < text.size() && (text[i + 1] == '?' || text[i + 1] == '!')) continue;
    const bool closing = i + 1 < text.size() && text[i + 1] == '/';
    std::size_t b = i + (closing ? 2 : 1), e = b;
    while (e < text.size() && valid_name(std::string(1, text[e]))) ++e;
    const std::string name = text.substr(b, e - b);
    const auto gt = text.find('>', e);
    if (gt == std::string::npos) return;
    const bool self_closing = gt > 0 && text[gt - 1] == '/';
    if (closing) {
      if (!stack.empty()) stack.pop_back();
      continue;
    }
    if (stack.size() == 1) lines.emplace(line_key(name, ""), line);
    if (stack.size() == 2) lines.emplace(line_key(stack[1], name), line);
    if (!self_closing) stack.push_back(name);
  }
}

}  // namespace

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text + ' ') {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    std::vector<std::size_t> prev(c.size() + 1), cur(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j)
        cur[j] =
            std::min({prev[j] + 1, cur[j - 1] + 1,
                      prev[j - 1] + (std::tolower(word[i - 1]) == std::tolower(c[j - 1]) ? 0 : 1)});
      std::swap(prev, cur);
    }
    if (prev[c.size()] < best_d) {
      best_d = prev[c.size()];
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, (word.size() + 2) / 3);
  return best_d <= limit ? best : "";
}

Deck Deck::from_ini_text(const std::string& text, const std::string& name,
                         const std::vector<std::string>& overrides) {
  Deck d;
  d.path_ = name;
  std::istringstream in(text);
  std::string raw, section;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string s = trim(raw);
    if (s.empty() || s[0] == ';' || s[0] == '#') continue;
    // Inline comments: ';' or '#' preceded by white space.
    for (std::size_t i = 1; i < s.size(); ++i)
      if ((s[i] == ';' || s[i] == '#') && std::isspace(static_cast<unsigned char>(s[i - 1]))) {
        s = trim(s.substr(0, i));
        break;
      }
    const std::string at = name + ":" + std::to_string(line) + ": ";
    if (s.front() == '[') {
      if (s.back() != ']') throw InputError(at + "section header must end with ']': " + s);
      section = trim(s.substr(1, s.size() - 2));
      if (!valid_name(section))
        throw InputError(at + "invalid section name '" + section +
                         "' (letters, digits, '_', '-', '.')");
      if (d.lines_.count(line_key(section, "")))
        throw InputError(at + "section [" + section + "] appears twice (first on line " +
                         std::to_string(d.lines_[line_key(section, "")]) + ")");
      d.lines_[line_key(section, "")] = line;
      d.tree_.push_back({section, pt::ptree()});
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      throw InputError(at + "expected 'key = value' or '[section]', got: " + s);
    const std::string key = trim(s.substr(0, eq)), value = trim(s.substr(eq + 1));
    if (section.empty()) throw InputError(at + "key '" + key + "' before any [section]");
    if (!valid_name(key) || key.find('.') != std::string::npos)
      throw InputError(at + "invalid key name '" + key + "' (letters, digits, '_', '-')");
    if (d.lines_.count(line_key(section, key)))
      throw InputError(at + "[" + section + "] " + key + " is set twice (first on line " +
                       std::to_string(d.lines_[line_key(section, key)]) + ")");
    d.lines_[line_key(section, key)] = line;
    d.tree_.get_child(path_of(section)).push_back({key, pt::ptree(value)});
  }
  d.apply_overrides(overrides);
  return d;
}

Deck Deck::load(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = read_file(path);
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".ini") return from_ini_text(text, path, overrides);
  if (ext != ".xml")
    throw InputError(path + ": unknown deck format '" + ext + "'; expected a .ini or .xml file");
  Deck d;
  d.path_ = path;
  check_xml_structure(text, path);
  pt::ptree doc;
  try {
    std::istringstream in(text);
    pt::read_xml(in, doc, pt::xml_parser::trim_whitespace | pt::xml_parser::no_comments);
  } catch (const pt::xml_parser_error& e) {
    throw InputError(path + ":" + std::to_string(e.line()) + ": " + e.message());
  }
  const auto root = doc.get_child_optional("cspm");
  if (!root || doc.size() != 1)
    throw InputError(path + ": the XML deck must have one root element <cspm>");
  scan_xml_lines(text, d.lines_);
  for (const auto& [section, body] : *root) {
    if (section == "<xmlattr>") continue;
    const std::string at = d.where(section);
    if (d.has_section(section)) throw InputError(at + ": section appears twice");
    pt::ptree sec;
    for (const auto& [key, value] : body) {
      if (key == "<xmlattr>") continue;
      if (!value.empty()) throw InputError(d.where(section, key) + ": expected a plain value");
      if (sec.get_child_optional(path_of(key)))
        throw InputError(d.where(section, key) + ": set twice");
      sec.push_back({key, pt::ptree(trim(value.data()))});
    }
    d.tree_.push_back({section, sec});
  }
  d.apply_overrides(overrides);
  return d;
}

void Deck::apply_overrides(const std::vector<std::string>& overrides) {
  overrides_.insert(overrides_.end(), overrides.begin(), overrides.end());
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const std::string lhs = trim(o.substr(0, eq));
    const auto dot = lhs.rfind('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == lhs.size())
      throw InputError("--set " + o +
                       ": expected section.key=value, e.g. --set simulation.t_end=0.1");
    const std::string section = lhs.substr(0, dot), key = lhs.substr(dot + 1);
    if (!valid_name(section) || !valid_name(key))
      throw InputError("--set " + o + ": invalid section or key name");
    if (!has_section(section)) {
      tree_.push_back({section, pt::ptree()});
      overridden_[line_key(section, "")] = o;
    }
    const std::string value = trim(o.substr(eq + 1));
    auto& sec = tree_.get_child(path_of(section));
    if (value.empty()) {  // "--set section.key=" removes the key: its default applies
      sec.erase(key);
      continue;
    }
    sec.put(path_of(key), value);
    overridden_[line_key(section, key)] = o;
  }
}

const pt::ptree* Deck::section_tree(const std::string& section) const {
  const auto it = tree_.find(section);
  return it == tree_.not_found() ? nullptr : &it->second;
}

bool Deck::has_section(const std::string& section) const {
  return section_tree(section);
}

bool Deck::has(const std::string& section, const std::string& key) const {
  return raw(section, key).has_value();
}

std::optional<std::string> Deck::raw(const std::string& section, const std::string& key) const {
  const auto* s = section_tree(section);
  if (!s) return std::nullopt;
  const auto it = s->find(key);
  if (it == s->not_found()) return std::nullopt;
  return it->second.data();
}

std::vector<std::string> Deck::keys(const std::string& section) const {
  std::vector<std::string> out;
  if (const auto* s = section_tree(section))
    for (const auto& kv : *s) out.push_back(kv.first);
  return out;
}

std::vector<std::string> Deck::sections() const {
  std::vector<std::string> out;
  for (const auto& kv : tree_) out.push_back(kv.first);
  return out;
}

std::string Deck::where(const std::string& section, const std::string& key) const {
  const std::string lk = line_key(section, key);
  const std::string what = "[" + section + "]" + (key.empty() ? "" : " " + key);
  if (const auto o = overridden_.find(lk); o != overridden_.end())
    return "--set " + o->second + " (" + path_ + " " + what + ")";
  const auto it = lines_.find(lk);
  if (it == lines_.end()) return path_ + ": " + what;
  return path_ + ":" + std::to_string(it->second) + ": " + what;
}

Params Deck::params(const std::string& section, const ParamList& specs,
                    const std::set<std::string>& extra_keys) const {
  std::vector<std::string> valid(extra_keys.begin(), extra_keys.end());
  for (const auto& s : specs.specs()) valid.push_back(s.name);
  for (const auto& key : keys(section)) {
    if (extra_keys.count(key) || specs.find(key)) continue;
    std::string msg = where(section, key) + ": unknown key '" + key + "'. Valid keys of [" +
                      section + "] are: (" + join(valid) + ")";
    const std::string near = closest_match(key, valid);
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    throw InputError(msg);
  }
  Params out;
  for (const auto& spec : specs.specs()) {
    const auto text = raw(section, spec.name);
    if (!text && spec.required() && !has_section(section)) {
      // No such section: a mistyped name is the likelier cause than a forgotten key.
      const std::string near = closest_match(section, sections());
      if (!near.empty())
        throw InputError(where(near) + ": unknown section [" + near + "]. Did you mean [" +
                         section + "]? (it holds the required key '" + spec.name +
                         "': " + spec.doc + ")");
    }
    if (!text && spec.required())
      throw InputError(path_ + ": [" + section + "]: missing required key '" + spec.name + "' (" +
                       spec.doc + "; expected " + spec.expected() + ")");
    if (!text && spec.optional()) continue;
    std::string value = text ? *text : *spec.default_value;
    if (spec.file && !value.empty() && std::filesystem::path(value).is_relative())
      value = (std::filesystem::path(path_).parent_path() / value).string();
    try {
      out.set(spec.name, parse_value(spec, value), text.has_value());
    } catch (const std::invalid_argument& e) {
      throw InputError((text ? where(section, spec.name)
                             : path_ + ": [" + section + "] " + spec.name + " (default)") +
                       ": " + e.what() + "; expected " + spec.expected() + " (" + spec.doc + ")");
    }
  }
  return out;
}

void Deck::check_sections(const std::set<std::string>& known) const {
  const std::vector<std::string> valid(known.begin(), known.end());
  for (const auto& s : sections()) {
    if (known.count(s)) continue;
    std::string msg =
        where(s) + ": unknown section [" + s + "]. Valid sections here are: (" + join(valid) + ")";
    const std::string near = closest_match(s, valid);
    if (!near.empty()) msg += ". Did you mean [" + near + "]?";
    throw InputError(msg);
  }
}

std::map<std::string, std::string> Deck::flat() const {
  std::map<std::string, std::string> out;
  for (const auto& [section, body] : tree_)
    for (const auto& [key, value] : body) out[section + "." + key] = value.data();
  return out;
}

}  // namespace cspm
