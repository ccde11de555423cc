// The streaming builder of summary.json (see json_writer.hpp): each begin_* adds a container to
// the innermost open one; only the innermost grows, so the pointers to the open ones stay valid.
#include "json_writer.hpp"

#include <stdexcept>

namespace cspm {

Json& JsonWriter::add(const std::string& key, Json v) {
  if (open_.empty()) throw std::logic_error("JsonWriter: a value outside any object or array");
  Json& top = *open_.back();
  if (!top.is_object()) return top.push(std::move(v));
  top.set(key, std::move(v));
  return *top.find(key);
}

JsonWriter& JsonWriter::begin_object(const std::string& key) {
  if (open_.empty()) {
    root_ = Json::object();
    open_.push_back(&root_);
  } else {
    open_.push_back(&add(key, Json::object()));
  }
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  open_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::begin_array(const std::string& key) {
  if (open_.empty()) {
    root_ = Json::array();
    open_.push_back(&root_);
  } else {
    open_.push_back(&add(key, Json::array()));
  }
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  open_.pop_back();
  return *this;
}

}  // namespace cspm
