// Exact Riemann solver for the ideal-gas Euler equations: Toro ch. 4 pressure function, Newton
// iteration (sec. 4.3) and sampling of all wave patterns (secs. 4.4-4.5).
#include "cspm/exact/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cspm::exact {
namespace {

constexpr double kTolerance = 1e-12;  // relative change of p between iterations
constexpr int kMaxIterations = 200;

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

void require_positive(double x, const char* what) {
  if (!(std::isfinite(x) && x > 0.0)) {
    throw std::invalid_argument(std::string("RiemannSolver: ") + what +
                                " must be positive and finite (got " + fmt(x) + ")");
  }
}

void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) {
    throw std::invalid_argument(std::string("RiemannSolver: ") + what + " must be finite (got " +
                                fmt(x) + ")");
  }
}

// f_K(p) and its derivative for one side (Toro sec. 4.2): shock branch for p > p_K, rarefaction
// branch for p <= p_K.
struct SideFunction {
  double value, derivative;
};

SideFunction side_function(double p, const GasState& s, double c, double g) {
  if (p > s.p) {
    const double a = 2.0 / ((g + 1.0) * s.rho);
    const double b = (g - 1.0) / (g + 1.0) * s.p;
    const double q = std::sqrt(a / (p + b));
    return {(p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (p + b))};
  }
  const double ratio = p / s.p;
  const double value = 2.0 * c / (g - 1.0) * (std::pow(ratio, 0.5 * (g - 1.0) / g) - 1.0);
  // At p = 0 the derivative is +infinity; the caller never takes a Newton step from p = 0.
  const double derivative = std::pow(ratio, -0.5 * (g + 1.0) / g) / (s.rho * c);
  return {value, derivative};
}

// Toro's adaptive initial guess (sec. 4.3.2, ch. 9): PVRS if the pressure ratio is small and the
// PVRS value lies between the data, else the two-rarefaction (below) or two-shock (above) guess.
double initial_guess(const GasState& l, const GasState& r, double cl, double cr, double g) {
  const double cup = 0.25 * (l.rho + r.rho) * (cl + cr);
  const double ppv = std::max(0.0, 0.5 * (l.p + r.p) + 0.5 * (l.v - r.v) * cup);
  const double pmin = std::min(l.p, r.p);
  const double pmax = std::max(l.p, r.p);
  double guess;
  if (pmax / pmin <= 2.0 && pmin <= ppv && ppv <= pmax) {
    guess = ppv;
  } else if (ppv < pmin) {
    const double z = 0.5 * (g - 1.0) / g;
    guess = std::pow(
        (cl + cr - 0.5 * (g - 1.0) * (r.v - l.v)) / (cl / std::pow(l.p, z) + cr / std::pow(r.p, z)),
        1.0 / z);
  } else {
    const double a_l = 2.0 / ((g + 1.0) * l.rho), b_l = (g - 1.0) / (g + 1.0) * l.p;
    const double a_r = 2.0 / ((g + 1.0) * r.rho), b_r = (g - 1.0) / (g + 1.0) * r.p;
    const double gl = std::sqrt(a_l / (ppv + b_l));
    const double gr = std::sqrt(a_r / (ppv + b_r));
    guess = (gl * l.p + gr * r.p - (r.v - l.v)) / (gl + gr);
  }
  // Keep the guess strictly positive (the iteration needs p > 0).
  return (std::isfinite(guess) && guess > 0.0) ? guess : 1e-6 * pmin;
}

}  // namespace

RiemannSolver::RiemannSolver(GasState left, GasState right, double gamma)
    : left_(left), right_(right), gamma_(gamma) {
  if (!(std::isfinite(gamma) && gamma > 1.0)) {
    throw std::invalid_argument("RiemannSolver: gamma must be finite and > 1 (got " + fmt(gamma) +
                                ")");
  }
  require_positive(left.rho, "left density rho");
  require_positive(left.p, "left pressure p");
  require_finite(left.v, "left velocity v");
  require_positive(right.rho, "right density rho");
  require_positive(right.p, "right pressure p");
  require_finite(right.v, "right velocity v");

  const double g = gamma_;
  c_left_ = std::sqrt(g * left.p / left.rho);
  c_right_ = std::sqrt(g * right.p / right.rho);

  // Pressure positivity condition: otherwise the two rarefactions leave a vacuum between them.
  const double du = right.v - left.v;
  const double du_crit = 2.0 * (c_left_ + c_right_) / (g - 1.0);
  if (!(du_crit > du)) {
    throw std::invalid_argument(
        "RiemannSolver: pressure positivity condition 2 (c_L + c_R)/(gamma - 1) > v_R - v_L "
        "violated (" +
        fmt(du_crit) + " <= " + fmt(du) + "): the states generate vacuum");
  }

  // Safeguarded Newton-Raphson on f(p) = f_L + f_R + du, which is monotone increasing and concave
  // with f(0) = du - du_crit < 0, so the root is unique and bracketed by [lo, hi].
  auto f = [&](double p) {
    const SideFunction fl = side_function(p, left_, c_left_, g);
    const SideFunction fr = side_function(p, right_, c_right_, g);
    return SideFunction{fl.value + fr.value + du, fl.derivative + fr.derivative};
  };
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();
  double p = initial_guess(left_, right_, c_left_, c_right_, g);
  bool converged = false;
  for (iterations_ = 1; iterations_ <= kMaxIterations; ++iterations_) {
    const SideFunction fp = f(p);
    if (fp.value == 0.0) {
      converged = true;
      break;
    }
    if (fp.value > 0.0) {
      hi = std::min(hi, p);
    } else {
      lo = std::max(lo, p);
    }
    double next = p - fp.value / fp.derivative;
    if (!(next > lo && next < hi)) {  // Newton left the bracket (or is NaN): bisect / expand
      next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * p;
    }
    const double change = 2.0 * std::abs(next - p) / (next + p);
    p = next;
    if (change < kTolerance) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    throw std::runtime_error("RiemannSolver: Newton iteration for p* did not converge in " +
                             std::to_string(kMaxIterations) + " iterations");
  }

  const SideFunction fl = side_function(p, left_, c_left_, g);
  const SideFunction fr = side_function(p, right_, c_right_, g);
  star_.p = p;
  star_.v = 0.5 * (left.v + right.v) + 0.5 * (fr.value - fl.value);

  const double g6 = (g - 1.0) / (g + 1.0);
  auto star_density = [&](const GasState& s, WaveKind kind) {
    const double ratio = p / s.p;
    return kind == WaveKind::Shock ? s.rho * (ratio + g6) / (g6 * ratio + 1.0)
                                   : s.rho * std::pow(ratio, 1.0 / g);
  };
  left_wave_ = p > left.p ? WaveKind::Shock : WaveKind::Rarefaction;
  right_wave_ = p > right.p ? WaveKind::Shock : WaveKind::Rarefaction;
  star_.rho_left = star_density(left_, left_wave_);
  star_.rho_right = star_density(right_, right_wave_);
}

double RiemannSolver::left_shock_speed() const {
  if (left_wave_ != WaveKind::Shock) return std::numeric_limits<double>::quiet_NaN();
  const double g = gamma_;
  return left_.v -
         c_left_ * std::sqrt(0.5 * (g + 1.0) / g * star_.p / left_.p + 0.5 * (g - 1.0) / g);
}

double RiemannSolver::right_shock_speed() const {
  if (right_wave_ != WaveKind::Shock) return std::numeric_limits<double>::quiet_NaN();
  const double g = gamma_;
  return right_.v +
         c_right_ * std::sqrt(0.5 * (g + 1.0) / g * star_.p / right_.p + 0.5 * (g - 1.0) / g);
}

double RiemannSolver::leftmost_speed() const {
  return left_wave_ == WaveKind::Shock ? left_shock_speed() : left_.v - c_left_;
}

double RiemannSolver::rightmost_speed() const {
  return right_wave_ == WaveKind::Shock ? right_shock_speed() : right_.v + c_right_;
}

double RiemannSolver::internal_energy(const GasState& s) const {
  return s.p / ((gamma_ - 1.0) * s.rho);
}

GasState RiemannSolver::sample(double xi) const {
  if (std::isnan(xi)) throw std::invalid_argument("RiemannSolver::sample: xi is NaN");
  return xi <= star_.v ? sample_left(xi) : sample_right(xi);
}

GasState RiemannSolver::sample_left(double xi) const {
  const double g = gamma_;
  const GasState star{star_.rho_left, star_.v, star_.p};
  if (left_wave_ == WaveKind::Shock) return xi <= left_shock_speed() ? left_ : star;
  const double head = left_.v - c_left_;
  const double tail = star_.v - c_left_ * std::pow(star_.p / left_.p, 0.5 * (g - 1.0) / g);
  if (xi <= head) return left_;
  if (xi >= tail) return star;
  // Inside the left fan (Toro sec. 4.4): v + 2c/(gamma-1) is constant, c = v - xi.
  const double k = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c_left_) * (left_.v - xi);
  return {left_.rho * std::pow(k, 2.0 / (g - 1.0)),
          2.0 / (g + 1.0) * (c_left_ + 0.5 * (g - 1.0) * left_.v + xi),
          left_.p * std::pow(k, 2.0 * g / (g - 1.0))};
}

GasState RiemannSolver::sample_right(double xi) const {
  const double g = gamma_;
  const GasState star{star_.rho_right, star_.v, star_.p};
  if (right_wave_ == WaveKind::Shock) return xi >= right_shock_speed() ? right_ : star;
  const double head = right_.v + c_right_;
  const double tail = star_.v + c_right_ * std::pow(star_.p / right_.p, 0.5 * (g - 1.0) / g);
  if (xi >= head) return right_;
  if (xi <= tail) return star;
  // Inside the right fan: v - 2c/(gamma-1) is constant, c = xi - v.
  const double k = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * c_right_) * (right_.v - xi);
  return {right_.rho * std::pow(k, 2.0 / (g - 1.0)),
          2.0 / (g + 1.0) * (-c_right_ + 0.5 * (g - 1.0) * right_.v + xi),
          right_.p * std::pow(k, 2.0 * g / (g - 1.0))};
}

}  // namespace cspm::exact
