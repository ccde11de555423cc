// Declared, typed, documented plugin parameters and their validated values.
// A plugin declares a ParamList; the deck section is checked against it (unknown keys are errors).
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cspm {

enum class ParamType { Real, Integer, Boolean, String, RealList, StringList };

const char* to_string(ParamType t);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Real;
  std::optional<std::string> default_value;  // textual; empty optional = required
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for String: the valid values (empty: any)
  std::string doc;

  bool required() const { return !default_value.has_value() && !is_optional; }
  bool is_optional = false;  // may be left out: no default, no value
  bool file = false;  // for String: a file name, relative to the deck's folder unless absolute

  bool optional() const { return is_optional; }
  /// Human description of the accepted values, e.g. "a real number > 0".
  std::string expected() const;
  /// The numeric bounds: "[a, b]", "(a, b]", "> a", ">= a", "<= b", or "" when unbounded.
  std::string range() const;
};

/// Builder for a plugin's parameter declarations.
class ParamList {
 public:
  /// Chainable modifier for the parameter just added.
  class Ref {
   public:
    explicit Ref(ParamSpec& s) : s_(s) {}
    Ref& min(double v) {
      s_.min = v;
      return *this;
    }
    Ref& positive() {
      s_.min = 0;
      s_.min_exclusive = true;
      return *this;
    }
    Ref& max(double v) {
      s_.max = v;
      return *this;
    }
    Ref& choices(std::vector<std::string> c) {
      s_.choices = std::move(c);
      return *this;
    }
    /// A file name: the value a plugin gets is relative to the deck's folder (or absolute).
    Ref& file() {
      s_.file = true;
      return *this;
    }

   private:
    ParamSpec& s_;
  };

  Ref real(const std::string& name, std::optional<double> def, const std::string& doc);
  /// A real that may be left out: no default, Params::given() tells whether it was set.
  Ref optional_real(const std::string& name, const std::string& doc);
  Ref integer(const std::string& name, std::optional<long> def, const std::string& doc);
  Ref boolean(const std::string& name, bool def, const std::string& doc);
  Ref string(const std::string& name, std::optional<std::string> def, const std::string& doc);
  Ref reals(const std::string& name, std::optional<std::string> def, const std::string& doc);
  Ref strings(const std::string& name, std::optional<std::string> def, const std::string& doc);

  /// Adds a declaration as it is (to join lists); a name declared twice is a logic_error.
  Ref add(ParamSpec s);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  std::vector<ParamSpec> specs_;
};

/// Validated parameter values of one plugin instance.
class Params {
 public:
  using Value =
      std::variant<double, long, bool, std::string, std::vector<double>, std::vector<std::string>>;

  double real(const std::string& name) const { return get<double>(name); }
  long integer(const std::string& name) const { return get<long>(name); }
  bool boolean(const std::string& name) const { return get<bool>(name); }
  const std::string& string(const std::string& name) const { return get<std::string>(name); }
  const std::vector<double>& reals(const std::string& name) const {
    return get<std::vector<double>>(name);
  }
  const std::vector<std::string>& strings(const std::string& name) const {
    return get<std::vector<std::string>>(name);
  }
  bool given(const std::string& name) const { return given_.count(name) > 0; }

  void set(const std::string& name, Value v, bool given) {
    values_[name] = std::move(v);
    if (given) given_[name] = true;
  }
  /// The values as text, in declaration order of the map (for summary.json).
  std::map<std::string, std::string> as_text() const;

 private:
  template <class T>
  const T& get(const std::string& name) const;
  std::map<std::string, Value> values_;
  std::map<std::string, bool> given_;
};

/// Parses one textual value as the spec says; throws std::invalid_argument with the reason.
Params::Value parse_value(const ParamSpec& spec, const std::string& text);

}  // namespace cspm
