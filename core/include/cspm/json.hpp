// A JSON value with ordered object members: what a postprocessor adds to summary.json, and how a
// study reads a case's summary.json back. Written and read by nlohmann-json; non-finite numbers
// are written as null.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cspm {

class Json {
 public:
  enum class Kind { null, boolean, integer, number, string, array, object };

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool v) : kind_(Kind::boolean), bool_(v) {}
  Json(int v) : Json(long(v)) {}
  Json(long v) : kind_(Kind::integer), int_(v) {}
  Json(double v) : kind_(Kind::number), number_(v) {}
  Json(std::string v) : kind_(Kind::string), string_(std::move(v)) {}
  Json(const char* v) : Json(std::string(v)) {}
  /// An array of numbers (written on one line).
  Json(const std::vector<double>& v);
  /// An object of string or number members, in key order.
  Json(const std::map<std::string, std::string>& m);
  Json(const std::map<std::string, double>& m);

  static Json object() { return Json(Kind::object); }
  static Json array() { return Json(Kind::array); }

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }
  bool is_object() const { return kind_ == Kind::object; }
  bool is_array() const { return kind_ == Kind::array; }

  /// Object: sets member `key` (kept in its place if it exists, else appended); returns *this.
  Json& set(const std::string& key, Json value);
  /// Array: appends `value`; returns the element added.
  Json& push(Json value);
  /// Object: the member `key`, or nullptr.
  const Json* find(const std::string& key) const;
  Json* find(const std::string& key);
  /// Object: the member `key`, appended as null if absent (then set it).
  Json& operator[](const std::string& key);

  /// The members of an object, in order; the elements of an array (keys empty).
  const std::vector<std::pair<std::string, Json>>& items() const { return items_; }

  /// A number (integer or not); NaN for anything else, null included.
  double number() const;
  /// An integer's value (kind integer); 0 for anything else.
  long integer() const { return kind_ == Kind::integer ? int_ : 0; }
  /// The boolean; false for anything else.
  bool boolean() const { return kind_ == Kind::boolean && bool_; }
  /// The string; empty for anything else.
  const std::string& string() const { return string_; }

  /// summary.json's layout: two spaces per level, one member a line, arrays of numbers on one
  /// line, numbers as nlohmann-json writes them (a real with a '.' or an exponent, so that it
  /// reads back as a real); a final newline after an object at the top.
  std::string dump() const;
  /// Parses JSON text, integers as integers; throws std::runtime_error naming the offset of the
  /// first error.
  static Json parse(const std::string& text);

 private:
  explicit Json(Kind k) : kind_(k) {}
  void dump(std::string& out, int depth) const;

  Kind kind_ = Kind::null;
  bool bool_ = false;
  long int_ = 0;
  double number_ = 0;
  std::string string_;
  std::vector<std::pair<std::string, Json>> items_;  // members or elements
};

}  // namespace cspm
