// The JSON value (cspm/json.hpp): summary.json's layout when written, and a strict recursive
// descent reader for a study reading the cases' summary.json back.
#include <cmath>
#include <cspm/json.hpp>
#include <cspm_internal/number_text.hpp>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace cspm {

namespace {

void put_number(std::string& out, double v) {
  if (!std::isfinite(v))
    out += "null";
  else
    append_number(out, v);
}

void put_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

class Reader {
 public:
  explicit Reader(const std::string& text) : s_(text) {}

  Json document() {
    Json v = value();
    space();
    if (i_ != s_.size()) fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("invalid JSON at offset " + std::to_string(i_) + ": " + what);
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r'))
      ++i_;
  }
  bool take(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  bool word(const char* w) {
    const std::string t(w);
    if (s_.compare(i_, t.size(), t) != 0) return false;
    i_ += t.size();
    return true;
  }

  Json value() {
    space();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return Json(string());
    if (word("null")) return Json();
    if (word("true")) return Json(true);
    if (word("false")) return Json(false);
    return number();
  }

  Json object() {
    expect('{');
    Json o = Json::object();
    if (take('}')) return o;
    do {
      space();
      const std::string key = string();
      expect(':');
      o.set(key, value());
    } while (take(','));
    expect('}');
    return o;
  }

  Json array() {
    expect('[');
    Json a = Json::array();
    if (take(']')) return a;
    do a.push(value());
    while (take(','));
    expect(']');
    return a;
  }

  std::string string() {
    if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string");
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      c = s_[i_++];
      switch (c) {
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) fail("short \\u escape");
          const unsigned long code = std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16);
          i_ += 4;
          if (code < 0x80) {  // summary.json escapes control characters only
            out += char(code);
          } else if (code < 0x800) {
            out += char(0xc0 | (code >> 6));
            out += char(0x80 | (code & 0x3f));
          } else {
            out += char(0xe0 | (code >> 12));
            out += char(0x80 | ((code >> 6) & 0x3f));
            out += char(0x80 | (code & 0x3f));
          }
          break;
        }
        default:
          out += c;  // \" \\ \/
      }
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }

  Json number() {
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const std::size_t start = i_;
    bool integral = true;
    for (std::size_t k = i_; k < s_.size(); ++k) {
      const char c = s_[k];
      if (c == '.' || c == 'e' || c == 'E') integral = false;
      if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.' ||
            c == 'e' || c == 'E'))
        break;
    }
    if (integral) {
      const long v = std::strtol(begin, &end, 10);
      if (end != begin) {
        i_ = start + std::size_t(end - begin);
        return Json(v);
      }
    }
    const double v = std::strtod(begin, &end);
    if (end == begin) fail("expected a value");
    i_ = start + std::size_t(end - begin);
    return Json(v);
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace

Json::Json(const std::vector<double>& v) : kind_(Kind::array) {
  for (double x : v) items_.emplace_back(std::string(), Json(x));
}

Json::Json(const std::map<std::string, std::string>& m) : kind_(Kind::object) {
  for (const auto& [k, v] : m) items_.emplace_back(k, Json(v));
}

Json::Json(const std::map<std::string, double>& m) : kind_(Kind::object) {
  for (const auto& [k, v] : m) items_.emplace_back(k, Json(v));
}

Json& Json::set(const std::string& key, Json value) {
  if (kind_ != Kind::object) throw std::logic_error("Json::set on a value that is not an object");
  if (Json* m = find(key))
    *m = std::move(value);
  else
    items_.emplace_back(key, std::move(value));
  return *this;
}

Json& Json::push(Json value) {
  if (kind_ != Kind::array) throw std::logic_error("Json::push on a value that is not an array");
  items_.emplace_back(std::string(), std::move(value));
  return items_.back().second;
}

const Json* Json::find(const std::string& key) const {
  if (kind_ != Kind::object) return nullptr;
  for (const auto& [k, v] : items_)
    if (k == key) return &v;
  return nullptr;
}

Json* Json::find(const std::string& key) {
  return const_cast<Json*>(std::as_const(*this).find(key));
}

Json& Json::operator[](const std::string& key) {
  if (Json* m = find(key)) return *m;
  set(key, Json());
  return items_.back().second;
}

double Json::number() const {
  if (kind_ == Kind::number) return number_;
  if (kind_ == Kind::integer) return double(int_);
  return NAN;
}

void Json::dump(std::string& out, int depth) const {
  switch (kind_) {
    case Kind::null:
      out += "null";
      return;
    case Kind::boolean:
      out += bool_ ? "true" : "false";
      return;
    case Kind::integer:
      out += std::to_string(int_);
      return;
    case Kind::number:
      put_number(out, number_);
      return;
    case Kind::string:
      put_string(out, string_);
      return;
    case Kind::array:
    case Kind::object:
      break;
  }
  const bool is_obj = kind_ == Kind::object;
  bool flat = !is_obj;  // an array of numbers goes on one line
  for (const auto& [k, v] : items_)
    if (v.kind_ != Kind::number && v.kind_ != Kind::integer && v.kind_ != Kind::null) flat = false;
  if (flat) {
    out += '[';
    for (std::size_t i = 0; i < items_.size(); ++i) {
      if (i) out += ", ";
      items_[i].second.dump(out, depth + 1);
    }
    out += ']';
    return;
  }
  out += is_obj ? '{' : '[';
  const std::string indent(std::size_t(2 * (depth + 1)), ' ');
  for (std::size_t i = 0; i < items_.size(); ++i) {
    out += i ? ",\n" : "\n";
    out += indent;
    if (is_obj) {
      put_string(out, items_[i].first);
      out += ": ";
    }
    items_[i].second.dump(out, depth + 1);
  }
  if (!items_.empty()) out += "\n" + std::string(std::size_t(2 * depth), ' ');
  out += is_obj ? '}' : ']';
}

std::string Json::dump() const {
  std::string out;
  dump(out, 0);
  if (kind_ == Kind::object) out += '\n';
  return out;
}

Json Json::parse(const std::string& text) {
  return Reader(text).document();
}

}  // namespace cspm
