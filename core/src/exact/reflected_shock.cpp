// Exact shock reflection from a fixed or moving slip wall: METHOD.md Eq. 6 and Eq. 7, and the
// moving-wall case from Toro ch. 4 shock (p > p1) and rarefaction (p < p1) relations.
#include "cspm/exact/reflected_shock.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cspm::exact {
namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

void require_gamma(double gamma, const char* where) {
  if (!(std::isfinite(gamma) && gamma > 1.0)) {
    throw std::invalid_argument(std::string(where) + ": gamma must be finite and > 1 (got " +
                                fmt(gamma) + ")");
  }
}

}  // namespace

ReflectedShock reflect_from_wall(const GasState& behind, double wall_velocity, double gamma) {
  constexpr const char* kWhere = "reflect_from_wall";
  require_gamma(gamma, kWhere);
  if (!(std::isfinite(behind.rho) && behind.rho > 0.0)) {
    throw std::invalid_argument(std::string(kWhere) +
                                ": density rho1 must be positive and finite (got " +
                                fmt(behind.rho) + ")");
  }
  if (!(std::isfinite(behind.p) && behind.p > 0.0)) {
    throw std::invalid_argument(std::string(kWhere) +
                                ": pressure p1 must be positive and finite (got " + fmt(behind.p) +
                                ")");
  }
  if (!std::isfinite(behind.v) || !std::isfinite(wall_velocity)) {
    throw std::invalid_argument(std::string(kWhere) +
                                ": gas velocity v1 and wall velocity V must be finite");
  }

  const double g = gamma;
  const double p1 = behind.p, rho1 = behind.rho, v1 = behind.v;
  const double w = v1 - wall_velocity;  // speed at which the gas runs into the wall
  const double nan = std::numeric_limits<double>::quiet_NaN();

  if (w > 0.0) {
    // Shock: (p2 - p1) sqrt(A/(p2 + B)) = w  <=>  A q^2 - w^2 q - w^2 (p1 + B) = 0, q = p2 - p1.
    const double a = 2.0 / ((g + 1.0) * rho1);
    const double b = (g - 1.0) / (g + 1.0) * p1;
    const double q = (w * w + w * std::sqrt(w * w + 4.0 * a * (p1 + b))) / (2.0 * a);
    const double p2 = p1 + q;
    const double ratio = p2 / p1;
    const double g6 = (g - 1.0) / (g + 1.0);
    const double rho2 = rho1 * (ratio + g6) / (g6 * ratio + 1.0);
    const double mass_flux = std::sqrt((p2 + b) / a);  // rho1 (v1 - S) = rho2 (V - S)
    return {true, p2, rho2, wall_velocity, v1 - mass_flux / rho1};
  }
  if (w == 0.0) return {false, p1, rho1, v1, nan};

  // Receding faster than the gas: a left-facing rarefaction brings the gas at the wall to V,
  // 2 c1/(g-1) [(p/p1)^((g-1)/(2g)) - 1] = w < 0, unless the wall outruns the escape speed.
  const double c1 = std::sqrt(g * p1 / rho1);
  const double escape = 2.0 * c1 / (g - 1.0);
  if (-w >= escape) return {false, 0.0, 0.0, v1 + escape, nan};
  const double p = p1 * std::pow(1.0 + 0.5 * (g - 1.0) * w / c1, 2.0 * g / (g - 1.0));
  return {false, p, rho1 * std::pow(p / p1, 1.0 / g), wall_velocity, nan};
}

double fixed_wall_pressure_ratio(double p1_over_p0, double gamma) {
  require_gamma(gamma, "fixed_wall_pressure_ratio");
  if (!(std::isfinite(p1_over_p0) && p1_over_p0 >= 1.0)) {
    throw std::invalid_argument(
        "fixed_wall_pressure_ratio: p1/p0 must be finite and >= 1 for a shock (got " +
        fmt(p1_over_p0) + ")");
  }
  const double g = gamma;
  const double g6 = (g - 1.0) / (g + 1.0);
  return ((3.0 * g - 1.0) / (g + 1.0) * p1_over_p0 - g6) / (1.0 + g6 * p1_over_p0);
}

double gas_velocity_behind_shock(double x, double c0, double gamma) {
  require_gamma(gamma, "gas_velocity_behind_shock");
  if (!(std::isfinite(x) && x >= 0.0)) {
    throw std::invalid_argument(
        "gas_velocity_behind_shock: shock strength x = (p1 - p0)/p0 must be finite and >= 0 "
        "(got " +
        fmt(x) + ")");
  }
  if (!(std::isfinite(c0) && c0 > 0.0)) {
    throw std::invalid_argument(
        "gas_velocity_behind_shock: sound speed c0 must be positive and finite (got " + fmt(c0) +
        ")");
  }
  const double g = gamma;
  return c0 / g * x / std::sqrt(1.0 + 0.5 * (g + 1.0) / g * x);
}

}  // namespace cspm::exact
