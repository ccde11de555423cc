// Streaming builder of summary.json's JSON tree (cspm/json.hpp): objects, arrays, numbers,
// strings, booleans; the postprocessors add their parts to the tree before it is written.
#pragma once

#include <cspm/json.hpp>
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
  JsonWriter& value(const std::string& key, double v) { return put(key, Json(v)); }
  JsonWriter& value(const std::string& key, long v) { return put(key, Json(v)); }
  JsonWriter& value(const std::string& key, int v) { return value(key, long(v)); }
  JsonWriter& value(const std::string& key, bool v) { return put(key, Json(v)); }
  JsonWriter& value(const std::string& key, const std::string& v) { return put(key, Json(v)); }
  JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& value(const std::string& key, const std::vector<double>& v) {
    return put(key, Json(v));
  }
  JsonWriter& object(const std::string& key, const std::map<std::string, std::string>& m) {
    return put(key, Json(m));
  }
  JsonWriter& object(const std::string& key, const std::map<std::string, double>& m) {
    return put(key, Json(m));
  }
  /// The innermost open object or array, to add a whole part to at once.
  Json& open() { return *open_.back(); }
  /// The text of the finished tree.
  std::string str() const { return root_.dump(); }

 private:
  /// Adds v to the innermost open container (as member `key` of an object); returns it there.
  Json& add(const std::string& key, Json v);
  JsonWriter& put(const std::string& key, Json v) {
    add(key, std::move(v));
    return *this;
  }
  Json root_;
  std::vector<Json*> open_;  // the open containers, outermost first
};

}  // namespace cspm
