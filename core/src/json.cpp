// The JSON value (cspm/json.hpp) over nlohmann-json: its reader and writer, summary.json's layout
// (cspm_internal/json_text.hpp), and the conversions between cspm::Json and nlohmann's value.
#include <climits>
#include <cmath>
#include <cspm/json.hpp>
#include <cspm_internal/json_text.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cspm {

namespace internal {

OrderedJson to_ordered_json(const Json& v) {
  switch (v.kind()) {
    case Json::Kind::null:
      return nullptr;
    case Json::Kind::boolean:
      return v.boolean();
    case Json::Kind::integer:
      return v.integer();
    case Json::Kind::number:
      return v.number();
    case Json::Kind::string:
      return v.string();
    case Json::Kind::array: {
      OrderedJson a = OrderedJson::array();
      for (const auto& [k, e] : v.items()) a.push_back(to_ordered_json(e));
      return a;
    }
    case Json::Kind::object: {
      OrderedJson o = OrderedJson::object();
      for (const auto& [k, e] : v.items()) o[k] = to_ordered_json(e);
      return o;
    }
  }
  return nullptr;
}

Json from_ordered_json(const OrderedJson& v) {
  using T = OrderedJson::value_t;
  switch (v.type()) {
    case T::null:
    case T::discarded:
      return Json();
    case T::boolean:
      return Json(v.get<bool>());
    case T::number_integer:
      return Json(v.get<long>());
    case T::number_unsigned: {
      const auto u = v.get<std::uint64_t>();
      return u <= std::uint64_t(LONG_MAX) ? Json(long(u)) : Json(double(u));
    }
    case T::number_float:
      return Json(v.get<double>());
    case T::string:
      return Json(v.get<std::string>());
    case T::binary:
      throw std::runtime_error("JSON: binary values have no cspm::Json form");
    case T::array: {
      Json a = Json::array();
      for (const auto& e : v) a.push(from_ordered_json(e));
      return a;
    }
    case T::object: {
      Json o = Json::object();
      for (const auto& [k, e] : v.items()) o.set(k, from_ordered_json(e));
      return o;
    }
  }
  return Json();
}

namespace {

/// A scalar (or a key) as nlohmann-json writes it; text that is not UTF-8 gets U+FFFD instead of
/// an exception (a deck path may hold any bytes).
std::string scalar(const OrderedJson& v) {
  return v.dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
}

void put(std::string& out, const OrderedJson& v, int depth) {
  if (!v.is_structured()) {
    out += scalar(v);
    return;
  }
  const bool is_obj = v.is_object();
  bool flat = !is_obj;  // an array of numbers goes on one line
  for (const auto& e : v)
    if (!e.is_number() && !e.is_null()) flat = false;
  if (flat) {
    out += '[';
    bool first = true;
    for (const auto& e : v) {
      if (!first) out += ", ";
      first = false;
      out += scalar(e);
    }
    out += ']';
    return;
  }
  out += is_obj ? '{' : '[';
  const std::string indent(std::size_t(2 * (depth + 1)), ' ');
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    out += first ? "\n" : ",\n";
    first = false;
    out += indent;
    if (is_obj) {
      out += scalar(OrderedJson(it.key()));
      out += ": ";
    }
    put(out, it.value(), depth + 1);
  }
  if (!v.empty()) out += "\n" + std::string(std::size_t(2 * depth), ' ');
  out += is_obj ? '}' : ']';
}

}  // namespace

std::string json_text(const OrderedJson& v) {
  std::string out;
  put(out, v, 0);
  if (v.is_object()) out += '\n';
  return out;
}

OrderedJson parse_json(const std::string& text) {
  try {
    return OrderedJson::parse(text);
  } catch (const OrderedJson::parse_error& e) {
    throw std::runtime_error("invalid JSON at offset " + std::to_string(e.byte) + ": " + e.what());
  }
}

OrderedJson read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return parse_json(text.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace internal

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

std::string Json::dump() const {
  return internal::json_text(internal::to_ordered_json(*this));
}

Json Json::parse(const std::string& text) {
  return internal::from_ordered_json(internal::parse_json(text));
}

}  // namespace cspm
