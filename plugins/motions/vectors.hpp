// What the motion laws share: a vector parameter read with its size checked, and vectors as
// text (cspm check) and as JSON (summary.json).
#pragma once

#include <cspm/errors.hpp>
#include <cspm/json.hpp>
#include <cspm/params.hpp>
#include <cspm/types.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace cspm::motion {

/// Vectors of Dim numbers each from a list of count x Dim numbers (the key's name in the error).
template <int Dim>
std::vector<Vec<Dim>> vectors(const std::vector<double>& v, const std::string& key,
                              std::size_t count) {
  if (v.size() != count * Dim)
    throw InputError(key + ": expected " + std::to_string(count * Dim) + " numbers (" +
                     std::to_string(count) + " x " + std::to_string(Dim) + "), got " +
                     std::to_string(v.size()));
  std::vector<Vec<Dim>> out(count);
  for (std::size_t k = 0; k < count; ++k)
    for (int d = 0; d < Dim; ++d) out[k][d] = v[k * Dim + std::size_t(d)];
  return out;
}

template <int Dim>
Vec<Dim> vector(const Params& p, const std::string& key) {
  return vectors<Dim>(p.reals(key), key, 1)[0];
}

/// A number as text, 6 significant digits (`0.25`, not std::to_string's `0.250000`).
inline std::string text(double x) {
  std::ostringstream o;
  o.precision(6);
  o << x;
  return o.str();
}

template <int Dim>
std::string text(const Vec<Dim>& v) {
  std::ostringstream o;
  o.precision(6);
  o << "(";
  for (int d = 0; d < Dim; ++d) o << (d ? ", " : "") << v[d];
  return o.str() + ")";
}

template <int Dim>
Json json(const Vec<Dim>& v) {
  return Json(std::vector<double>(v.data(), v.data() + Dim));
}

}  // namespace cspm::motion
