// Declared plugin parameters: builder, textual parsing with type and range checks.
// Deck::params (deck.cpp) applies these to a deck section.
#include <cerrno>
#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/params.hpp>
#include <cspm_internal/number_text.hpp>
#include <cstdlib>
#include <stdexcept>

namespace cspm {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Real:
      return "real";
    case ParamType::Integer:
      return "integer";
    case ParamType::Boolean:
      return "boolean";
    case ParamType::String:
      return "string";
    case ParamType::RealList:
      return "list of reals";
    case ParamType::StringList:
      return "list of names";
  }
  return "?";
}

namespace {

/// Shortest text that reads back to the same double ("1.4", not "1.3999999999999999").
std::string fmt_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

double parse_real(const std::string& text) {
  const char* b = text.c_str();
  char* e = nullptr;
  errno = 0;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0')
    throw std::invalid_argument("'" + text + "' is not a finite real number");
  if (errno == ERANGE && std::abs(v) < 1)
    throw std::invalid_argument("'" + text +
                                "' underflows a double (its magnitude is below 2.2e-308)");
  if (errno == ERANGE)
    throw std::invalid_argument("'" + text +
                                "' overflows a double (its magnitude is above 1.8e308)");
  if (!std::isfinite(v)) throw std::invalid_argument("'" + text + "' is not a finite real number");
  return v;
}

long parse_integer(const std::string& text) {
  const char* b = text.c_str();
  char* e = nullptr;
  errno = 0;
  const long v = std::strtol(b, &e, 10);
  if (e == b || *e != '\0') throw std::invalid_argument("'" + text + "' is not an integer");
  if (errno == ERANGE)
    throw std::invalid_argument("'" + text + "' is out of the range of an integer (64 bits)");
  return v;
}

}  // namespace

std::string ParamSpec::expected() const {
  std::string s;
  switch (type) {
    case ParamType::Real:
      s = "a real number";
      break;
    case ParamType::Integer:
      s = "an integer";
      break;
    case ParamType::Boolean:
      return "true or false";
    case ParamType::String:
      if (file) return "a file name (relative to the deck's folder)";
      return choices.empty() ? "a name" : "one of (" + join(choices) + ")";
    case ParamType::RealList:
      s = "a list of real numbers";
      break;
    case ParamType::StringList:
      return choices.empty() ? "a list of names" : "a list of names from (" + join(choices) + ")";
  }
  const std::string r = range();
  if (!r.empty()) s += (std::isfinite(min) && std::isfinite(max) ? " in " : " ") + r;
  return s;
}

std::string ParamSpec::range() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return (min_exclusive ? "(" : "[") + fmt_number(min) + ", " + fmt_number(max) + "]";
  if (has_min) return (min_exclusive ? "> " : ">= ") + fmt_number(min);
  if (has_max) return "<= " + fmt_number(max);
  return "";
}

Params::Value parse_value(const ParamSpec& spec, const std::string& text) {
  auto check_range = [&](double v) {
    const bool low = spec.min_exclusive ? v <= spec.min : v < spec.min;
    if (low || v > spec.max) throw std::invalid_argument(fmt_number(v) + " is out of range");
  };
  auto check_choice = [&](const std::string& v) {
    if (spec.choices.empty()) return;
    for (const auto& c : spec.choices)
      if (c == v) return;
    std::string msg = "'" + v + "' is not a valid choice";
    const std::string near = closest_match(v, spec.choices);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw std::invalid_argument(msg);
  };
  switch (spec.type) {
    case ParamType::Real: {
      const double v = parse_real(text);
      check_range(v);
      return v;
    }
    case ParamType::Integer: {
      const long v = parse_integer(text);
      check_range(double(v));
      return v;
    }
    case ParamType::Boolean:
      if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
      if (text == "false" || text == "no" || text == "off" || text == "0") return false;
      throw std::invalid_argument("'" + text + "' is not a boolean");
    case ParamType::String:
      check_choice(text);
      return text;
    case ParamType::RealList: {
      std::vector<double> out;
      for (const auto& item : split_list(text)) {
        out.push_back(parse_real(item));
        check_range(out.back());
      }
      return out;
    }
    case ParamType::StringList: {
      std::vector<std::string> out = split_list(text);
      for (const auto& item : out) check_choice(item);
      return out;
    }
  }
  throw std::logic_error("unhandled parameter type");
}

ParamList::Ref ParamList::add(ParamSpec s) {
  for (const auto& e : specs_)
    if (e.name == s.name) throw std::logic_error("parameter declared twice: " + s.name);
  specs_.push_back(std::move(s));
  return Ref(specs_.back());
}

ParamList::Ref ParamList::real(const std::string& name, std::optional<double> def,
                               const std::string& doc) {
  std::optional<std::string> d;
  if (def) d = fmt_number(*def);
  return add({name, ParamType::Real, d, -INFINITY, INFINITY, false, {}, doc});
}

ParamList::Ref ParamList::optional_real(const std::string& name, const std::string& doc) {
  ParamSpec spec{name, ParamType::Real, std::nullopt, -INFINITY, INFINITY, false, {}, doc};
  spec.is_optional = true;
  return add(spec);
}

ParamList::Ref ParamList::integer(const std::string& name, std::optional<long> def,
                                  const std::string& doc) {
  std::optional<std::string> d;
  if (def) d = std::to_string(*def);
  return add({name, ParamType::Integer, d, -INFINITY, INFINITY, false, {}, doc});
}

ParamList::Ref ParamList::boolean(const std::string& name, bool def, const std::string& doc) {
  return add(
      {name, ParamType::Boolean, def ? "true" : "false", -INFINITY, INFINITY, false, {}, doc});
}

ParamList::Ref ParamList::string(const std::string& name, std::optional<std::string> def,
                                 const std::string& doc) {
  return add({name, ParamType::String, def, -INFINITY, INFINITY, false, {}, doc});
}

ParamList::Ref ParamList::reals(const std::string& name, std::optional<std::string> def,
                                const std::string& doc) {
  return add({name, ParamType::RealList, def, -INFINITY, INFINITY, false, {}, doc});
}

ParamList::Ref ParamList::strings(const std::string& name, std::optional<std::string> def,
                                  const std::string& doc) {
  return add({name, ParamType::StringList, def, -INFINITY, INFINITY, false, {}, doc});
}

const ParamSpec* ParamList::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

template <class T>
const T& Params::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter not declared: " + name);
  const T* v = std::get_if<T>(&it->second);
  if (!v) throw std::logic_error("parameter read with the wrong type: " + name);
  return *v;
}
template const double& Params::get<double>(const std::string&) const;
template const long& Params::get<long>(const std::string&) const;
template const bool& Params::get<bool>(const std::string&) const;
template const std::string& Params::get<std::string>(const std::string&) const;
template const std::vector<double>& Params::get<std::vector<double>>(const std::string&) const;
template const std::vector<std::string>& Params::get<std::vector<std::string>>(
    const std::string&) const;

std::map<std::string, std::string> Params::as_text() const {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : values_) {
    std::string s;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, bool>) {
            s = x ? "true" : "false";
          } else if constexpr (std::is_same_v<T, double>) {
            s = fmt_number(x);
          } else if constexpr (std::is_same_v<T, long>) {
            s = std::to_string(x);
          } else if constexpr (std::is_same_v<T, std::string>) {
            s = x;
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            for (std::size_t i = 0; i < x.size(); ++i) s += (i ? " " : "") + fmt_number(x[i]);
          } else {
            s = join(x, " ");
          }
        },
        v);
    out[k] = s;
  }
  return out;
}

}  // namespace cspm
