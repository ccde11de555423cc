// Minimal streaming JSON writer (see json_writer.hpp); output is indented, one member a line.
// Used only for summary.json.
#include "json_writer.hpp"

#include <cmath>
#include <cstdio>

#include "number_text.hpp"

namespace cspm {

namespace {
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::string s;
  append_number(s, v);
  return s;
}
}  // namespace

std::string json_escape(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

void JsonWriter::prefix(const std::string& key) {
  if (!first_.empty()) {
    if (!first_.back()) out_ += ",";
    first_.back() = false;
    out_ += "\n" + std::string(2 * first_.size(), ' ');
  }
  if (!key.empty()) out_ += json_escape(key) + ": ";
}

JsonWriter& JsonWriter::begin_object(const std::string& key) {
  prefix(key);
  out_ += "{";
  first_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) out_ += "\n" + std::string(2 * first_.size(), ' ');
  out_ += "}";
  if (first_.empty()) out_ += "\n";
  return *this;
}

JsonWriter& JsonWriter::begin_array(const std::string& key) {
  prefix(key);
  out_ += "[";
  first_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) out_ += "\n" + std::string(2 * first_.size(), ' ');
  out_ += "]";
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, double v) {
  prefix(key);
  out_ += number(v);
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, long v) {
  prefix(key);
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, bool v) {
  prefix(key);
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, const std::string& v) {
  prefix(key);
  out_ += json_escape(v);
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, const std::vector<double>& v) {
  prefix(key);
  out_ += "[";
  for (std::size_t i = 0; i < v.size(); ++i) out_ += (i ? ", " : "") + number(v[i]);
  out_ += "]";
  return *this;
}

JsonWriter& JsonWriter::object(const std::string& key,
                               const std::map<std::string, std::string>& m) {
  begin_object(key);
  for (const auto& [k, v] : m) value(k, v);
  return end_object();
}

JsonWriter& JsonWriter::object(const std::string& key, const std::map<std::string, double>& m) {
  begin_object(key);
  for (const auto& [k, v] : m) value(k, v);
  return end_object();
}

}  // namespace cspm
