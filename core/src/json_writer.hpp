// Minimal streaming JSON writer for summary.json (objects, arrays, numbers, strings, booleans).
// Numbers keep 17 significant digits; non-finite numbers are written as null.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cspm {

class JsonWriter {
 public:
  JsonWriter& begin_object(const std::string& key = "");
  JsonWriter& end_object();
  JsonWriter& begin_array(const std::string& key = "");
  JsonWriter& end_array();
  JsonWriter& value(const std::string& key, double v);
  JsonWriter& value(const std::string& key, long v);
  JsonWriter& value(const std::string& key, int v) { return value(key, long(v)); }
  JsonWriter& value(const std::string& key, bool v);
  JsonWriter& value(const std::string& key, const std::string& v);
  JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& value(const std::string& key, const std::vector<double>& v);
  JsonWriter& object(const std::string& key, const std::map<std::string, std::string>& m);
  JsonWriter& object(const std::string& key, const std::map<std::string, double>& m);
  const std::string& str() const { return out_; }

 private:
  void prefix(const std::string& key);
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
};

std::string json_escape(const std::string& s);

}  // namespace cspm
