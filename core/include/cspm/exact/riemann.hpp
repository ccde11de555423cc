// Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro, Riemann Solvers and
// Numerical Methods for Fluid Dynamics, ch. 4); METHOD.md sec. 2's exact checks for the tube.
#pragma once

namespace cspm::exact {

/// Primitive state of an ideal gas: density, velocity, pressure.
struct GasState {
  double rho, v, p;
};

/// Star region (between the left and right nonlinear waves): pressure p*, velocity u* (the contact
/// speed) and the densities to the left and to the right of the contact discontinuity.
struct StarState {
  double p, v, rho_left, rho_right;
};

/// Kind of a nonlinear wave. A wave of zero strength (p* equal to the state's pressure) is reported
/// as a Rarefaction of zero width (Toro's convention p* <= p_K).
enum class WaveKind { Shock, Rarefaction };

/// Exact Riemann solver (Toro ch. 4). The star pressure is the root of
///   f(p) = f_L(p) + f_R(p) + (v_R - v_L) = 0,
///   f_K(p) = (p - p_K) sqrt(A_K / (p + B_K))                      for p > p_K (shock),
///   f_K(p) = 2 c_K/(gamma-1) [(p/p_K)^((gamma-1)/(2 gamma)) - 1]    for p <= p_K (rarefaction),
///   A_K = 2/((gamma+1) rho_K),  B_K = (gamma-1)/(gamma+1) p_K,
/// found by Newton-Raphson from Toro's adaptive initial guess (PVRS, or the two-rarefaction or
/// two-shock approximation, Toro sec. 4.3.2 and ch. 9), safeguarded by bisection on a bracket,
/// until the relative change 2|p_new - p_old|/(p_new + p_old) < 1e-12. Then u* = (v_L + v_R)/2 +
/// (f_R(p*) - f_L(p*))/2. All inputs are validated; the object is immutable once built.
class RiemannSolver {
 public:
  /// Ideal gas with ratio of specific heats gamma. Throws std::invalid_argument for non-positive
  /// (or non-finite) rho/p, non-finite v, gamma <= 1, or states that generate vacuum (pressure
  /// positivity condition 2 (c_L + c_R)/(gamma - 1) > v_R - v_L violated, Toro sec. 4.3.1), with a
  /// message naming the condition. Throws std::runtime_error if the iteration fails to converge
  /// (not expected for valid input).
  RiemannSolver(GasState left, GasState right, double gamma);

  const StarState& star() const { return star_; }
  WaveKind left_wave() const { return left_wave_; }
  WaveKind right_wave() const { return right_wave_; }
  const GasState& left() const { return left_; }
  const GasState& right() const { return right_; }
  double gamma() const { return gamma_; }
  /// Newton/bisection iterations used to find p*.
  int iterations() const { return iterations_; }

  /// Exact self-similar solution sampled at xi = (x - x0)/t (t > 0). A point exactly on the
  /// contact (xi == u*) gets the left star state; a point exactly on a shock gets the upstream
  /// (unshocked) state. Throws std::invalid_argument for NaN xi (+-infinity is fine).
  GasState sample(double xi) const;

  /// Specific internal energy p/((gamma-1) rho) of a sampled state (METHOD.md Eq. 5).
  double internal_energy(const GasState& s) const;

  /// Speed of the left-most wave front: the left shock speed, or the head of the left rarefaction
  /// v_L - c_L. Points with xi < leftmost_speed() are undisturbed (equal to the left state).
  double leftmost_speed() const;
  /// Speed of the right-most wave front: right shock speed, or rarefaction head v_R + c_R.
  double rightmost_speed() const;
  /// Lab-frame shock speeds (Toro sec. 4.4); NaN if that wave is a rarefaction.
  double left_shock_speed() const;
  double right_shock_speed() const;

 private:
  GasState sample_left(double xi) const;
  GasState sample_right(double xi) const;

  GasState left_, right_;
  double gamma_;
  double c_left_, c_right_;  // sound speeds of the initial states
  StarState star_{};
  WaveKind left_wave_{}, right_wave_{};
  int iterations_ = 0;
};

}  // namespace cspm::exact
