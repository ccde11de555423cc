// Reference solver for the 2D explosion (METHOD.md sec. 7.5): MUSCL-Hancock + HLLC finite volumes
// for the radial Euler equations (r^a U)_t + (r^a F)_r = (0, a r^(a-1) p, 0), a = 0/1/2.
#include "cspm/exact/radial_euler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cspm::exact {

namespace {

struct Flux {
  double mass, mom, energy;
};

// van Leer's harmonic limiter 2ab/(a+b) (0 at extrema) on the three primitives at once: the three
// quotients share one division (the solver is divider-bound), with a per-component fallback when
// the product of the denominators leaves the safe range (tiny differences ahead of a wave).
inline void van_leer3(const double (&a)[3], const double (&b)[3], double (&slope)[3]) {
  double num[3], den[3];
  for (int k = 0; k < 3; ++k) {
    const double ab = a[k] * b[k];
    num[k] = ab > 0.0 ? 2.0 * ab : 0.0;
    den[k] = ab > 0.0 ? a[k] + b[k] : 1.0;
  }
  const double d = den[0] * den[1] * den[2];
  const double ad = std::abs(d);
  if (ad > 1e-250 && ad < 1e250) {
    const double inv = 1.0 / d;
    slope[0] = num[0] * (den[1] * den[2]) * inv;
    slope[1] = num[1] * (den[0] * den[2]) * inv;
    slope[2] = num[2] * (den[0] * den[1]) * inv;
  } else {
    for (int k = 0; k < 3; ++k) slope[k] = num[k] / den[k];
  }
}

inline GasState mirror(const GasState& s) {
  return {s.rho, -s.v, s.p};
}

// HLLC flux (Toro sec. 10.4, Eqs. 10.26, 10.37-10.39) with Davis's wave-speed estimates
// S_L = min(u_L - c_L, u_R - c_R), S_R = max(u_L + c_L, u_R + c_R) (Toro Eq. 10.48).
inline Flux hllc(const GasState& l, const GasState& r, double g) {
  const double inv_rr = 1.0 / (l.rho * r.rho);
  const double cl = std::sqrt(g * l.p * r.rho * inv_rr);
  const double cr = std::sqrt(g * r.p * l.rho * inv_rr);
  const double sl = std::min(l.v - cl, r.v - cr);
  const double sr = std::max(l.v + cl, r.v + cr);
  const double gm1 = g - 1.0;
  if (sl >= 0.0) {
    const double el = l.p / gm1 + 0.5 * l.rho * l.v * l.v;
    return {l.rho * l.v, l.rho * l.v * l.v + l.p, (el + l.p) * l.v};
  }
  if (sr <= 0.0) {
    const double er = r.p / gm1 + 0.5 * r.rho * r.v * r.v;
    return {r.rho * r.v, r.rho * r.v * r.v + r.p, (er + r.p) * r.v};
  }
  const double ml = l.rho * (sl - l.v);  // < 0
  const double mr = r.rho * (sr - r.v);  // > 0
  // S* = num / den (Toro Eq. 10.37), den < 0.
  const double num = r.p - l.p + l.v * ml - r.v * mr;
  const double den = ml - mr;
  const bool left = num <= 0.0;  // S* >= 0
  const GasState& s = left ? l : r;
  const double sk = left ? sl : sr;
  const double mk = left ? ml : mr;
  const double ek = s.p / gm1 + 0.5 * s.rho * s.v * s.v;
  // U*_K - U_K = d (rho_K, rho_K S_K, E_K + p_K + m_K S*), d = (S* - u_K)/(S_K - S*), m_K =
  // rho_K (S_K - u_K): Toro's Eq. 10.39 rearranged so that it vanishes exactly when S* = u_K (a
  // uniform state at rest has exactly zero mass flux). One division gives both S* and d.
  const double q = sk * den - num;  // den (S_K - S*)
  const double inv = 1.0 / (den * q);
  const double ss = num * q * inv;
  const double d = (num - s.v * den) * den * inv;
  return {s.rho * s.v + sk * d * s.rho, s.rho * s.v * s.v + s.p + sk * d * s.rho * sk,
          (ek + s.p) * s.v + sk * d * (ek + s.p + mk * ss)};
}

void validate_state(const GasState& s, const char* name) {
  if (!(std::isfinite(s.rho) && std::isfinite(s.v) && std::isfinite(s.p)) || !(s.rho > 0.0) ||
      !(s.p > 0.0)) {
    throw std::invalid_argument(std::string("solve_radial: ") + name +
                                " state needs finite rho > 0, p > 0 and finite v");
  }
}

void validate(const RadialProblem& pb) {
  if (!(std::isfinite(pb.r_max) && pb.r_max > 0.0)) {
    throw std::invalid_argument("solve_radial: r_max must be finite and > 0");
  }
  if (!(pb.r0 > 0.0 && pb.r0 < pb.r_max)) {
    throw std::invalid_argument("solve_radial: r0 must lie in (0, r_max)");
  }
  if (pb.cells < 4) throw std::invalid_argument("solve_radial: cells must be >= 4");
  if (!(pb.cfl > 0.0 && pb.cfl <= 1.0)) {
    throw std::invalid_argument("solve_radial: cfl must lie in (0, 1]");
  }
  if (!(std::isfinite(pb.gamma) && pb.gamma > 1.0)) {
    throw std::invalid_argument("solve_radial: gamma must be finite and > 1");
  }
  if (pb.geometry < 0 || pb.geometry > 2) {
    throw std::invalid_argument(
        "solve_radial: geometry must be 0 (planar), 1 (cylindrical) or 2 "
        "(spherical)");
  }
  validate_state(pb.inner, "inner");
  validate_state(pb.outer, "outer");
}

// MUSCL-Hancock + HLLC solver. Each step is a single pass over the cells: predict cell i, compute
// the flux through its left face, update cell i-1 (both its faces are known) and convert it back
// to primitives, which also gives the wave speed for the next step's dt.
class RadialSolver {
 public:
  explicit RadialSolver(const RadialProblem& pb)
      : n_(pb.cells),
        a_(pb.geometry),
        g_(pb.gamma),
        cfl_(pb.cfl),
        dr_(pb.r_max / pb.cells),
        rc_(n_),
        geo_(n_),
        inv_vol_(n_),
        area_(n_ + 1),
        rho_(n_),
        mom_(n_),
        en_(n_),
        w_(n_ + 2),
        inv_rho_(n_ + 2) {
    const auto face = [&](int i) { return pb.r_max * i / n_; };
    const auto rpow = [&](double r) { return a_ == 0 ? r : (a_ == 1 ? r * r : r * r * r); };
    for (int i = 0; i <= n_; ++i) {
      const double r = face(i);
      area_[i] = a_ == 0 ? 1.0 : (a_ == 1 ? r : r * r);
    }
    const double e_in = pb.inner.p / (g_ - 1.0) + 0.5 * pb.inner.rho * pb.inner.v * pb.inner.v;
    const double e_out = pb.outer.p / (g_ - 1.0) + 0.5 * pb.outer.rho * pb.outer.v * pb.outer.v;
    double smax = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double lo = face(i), hi = face(i + 1);
      rc_[i] = 0.5 * (lo + hi);
      geo_[i] = a_ / rc_[i];
      inv_vol_[i] = (a_ + 1) / (rpow(hi) - rpow(lo));
      // Fraction of the cell's volume inside r0.
      double f = 1.0;
      if (lo >= pb.r0) {
        f = 0.0;
      } else if (hi > pb.r0) {
        f = (rpow(pb.r0) - rpow(lo)) / (rpow(hi) - rpow(lo));
      }
      rho_[i] = f * pb.inner.rho + (1.0 - f) * pb.outer.rho;
      mom_[i] = f * pb.inner.rho * pb.inner.v + (1.0 - f) * pb.outer.rho * pb.outer.v;
      en_[i] = f * e_in + (1.0 - f) * e_out;
      smax = to_primitive(i, smax);
    }
    set_ghosts();
    smax_ = smax;
    lo_ = 0;
    hi_ = n_ - 1;
    shrink_window();
  }

  // Advances to t_end (>= the current time).
  void advance_to(double t_end) {
    while (t_ < t_end) {
      double dt = cfl_ * dr_ / smax_;
      bool last = false;
      if (t_ + dt >= t_end) {
        dt = t_end - t_;
        last = true;
      }
      step(dt);
      t_ = last ? t_end : t_ + dt;
      if (++steps_ > kMaxSteps) {
        throw std::runtime_error("solve_radial: more than " + std::to_string(kMaxSteps) +
                                 " steps (time step collapsed?)");
      }
    }
  }

  RadialProfile profile() const {
    RadialProfile prof;
    prof.t = t_;
    prof.r = rc_;
    prof.rho.resize(n_);
    prof.v.resize(n_);
    prof.p.resize(n_);
    for (int i = 0; i < n_; ++i) {
      prof.rho[i] = w_[i + 1].rho;
      prof.v[i] = w_[i + 1].v;
      prof.p[i] = w_[i + 1].p;
    }
    return prof;
  }

 private:
  static constexpr long kMaxSteps = 100'000'000;

  // Primitives of cell i into w_[i + 1] (and 1/rho into inv_rho_[i + 1]); returns
  // max(smax, |v| + c). Throws if the state is unphysical.
  double to_primitive(int i, double smax) {
    const double rho = rho_[i];
    const double ir = 1.0 / rho;
    const double v = mom_[i] * ir;
    const double p = (g_ - 1.0) * (en_[i] - 0.5 * mom_[i] * v);
    if (!(rho > 0.0 && p > 0.0 && std::isfinite(rho) && std::isfinite(p) && std::isfinite(v))) {
      throw std::runtime_error(
          "solve_radial: non-positive or non-finite density or pressure in "
          "cell " +
          std::to_string(i) + " at t = " + std::to_string(t_));
    }
    w_[i + 1] = {rho, v, p};
    inv_rho_[i + 1] = ir;
    const double c2 = g_ * p * ir;
    const double room = smax - std::abs(v);  // |v| + c > smax  <=>  c^2 > room^2 or room < 0
    if (room < 0.0 || c2 > room * room) smax = std::abs(v) + std::sqrt(c2);
    return smax;
  }

  void set_ghosts() {
    w_[0] = mirror(w_[1]);
    w_[n_ + 1] = mirror(w_[n_]);
  }

  // Hancock predictor of cell i: face values l (at r_{i-1/2}) and r (at r_{i+1/2}) at the half
  // step, and the cell-centre pressure at the half step.
  void predict(int i, double hdr, double ht, GasState& l, GasState& r, double& p_half) const {
    const GasState& wm = w_[i];
    const GasState& w = w_[i + 1];
    const GasState& wp = w_[i + 2];
    double slope[3];
    van_leer3({w.rho - wm.rho, w.v - wm.v, w.p - wm.p}, {wp.rho - w.rho, wp.v - w.v, wp.p - w.p},
              slope);
    const double drho = slope[0], dv = slope[1], dp = slope[2];
    const double geo = geo_[i] * w.v;
    // Half-step change of the primitives (cell-centre Jacobian plus the geometric terms).
    const double rho_dot = -hdr * (w.v * drho + w.rho * dv) - ht * geo * w.rho;
    const double v_dot = -hdr * (w.v * dv + dp * inv_rho_[i + 1]);
    const double p_dot = -hdr * g_ * w.p * dv - hdr * w.v * dp - ht * geo * g_ * w.p;
    l = {w.rho - 0.5 * drho + rho_dot, w.v - 0.5 * dv + v_dot, w.p - 0.5 * dp + p_dot};
    r = {w.rho + 0.5 * drho + rho_dot, w.v + 0.5 * dv + v_dot, w.p + 0.5 * dp + p_dot};
    if (!(l.rho > 0.0 && l.p > 0.0 && r.rho > 0.0 && r.p > 0.0)) {
      l = w;  // first order in this cell
      r = w;
    }
    p_half = 0.5 * (l.p + r.p);
  }

  // Conservative update of cell i from its face fluxes (per unit area) fm (left) and fp (right).
  void update(int i, double dt, const Flux& fm, const Flux& fp, double p_half) {
    const double c = dt * inv_vol_[i];
    const double am = area_[i], ap = area_[i + 1];
    rho_[i] -= c * (ap * fp.mass - am * fm.mass);
    mom_[i] -= c * (ap * (fp.mom - p_half) - am * (fm.mom - p_half));
    en_[i] -= c * (ap * fp.energy - am * fm.energy);
  }

  // True if cell i (0-based) is at rest and equal to cell j (exact comparison).
  bool quiet_pair(int i, int j) const {
    const GasState& x = w_[i + 1];
    const GasState& y = w_[j + 1];
    return x.v == 0.0 && x.rho == y.rho && x.p == y.p && y.v == 0.0;
  }

  // Shrinks the active window [lo_, hi_] (cells outside it are quiet: on each side one uniform
  // state at rest). Such cells provably do not change (zero slopes, exact flux balance), so a step
  // only updates the window widened by the stencil's reach of 2 cells; the result is bit-identical
  // to updating every cell.
  void shrink_window() {
    while (lo_ < n_ && w_[lo_ + 1].v == 0.0 && (lo_ == 0 || quiet_pair(lo_, lo_ - 1))) ++lo_;
    if (lo_ == n_) {  // the whole domain is one uniform state at rest
      hi_ = n_ - 1;
      return;
    }
    while (hi_ > lo_ && w_[hi_ + 1].v == 0.0 && (hi_ == n_ - 1 || quiet_pair(hi_, hi_ + 1))) --hi_;
  }

  double sound_speed(int i) const {
    const GasState& w = w_[i + 1];
    return std::abs(w.v) + std::sqrt(g_ * w.p / w.rho);
  }

  // One MUSCL-Hancock step of the cells [max(0, lo_-2), min(n-1, hi_+2)]; updates smax_.
  void step(double dt) {
    if (lo_ > hi_) return;  // uniform at rest: nothing changes
    const int i0 = std::max(0, lo_ - 2), i1 = std::min(n_ - 1, hi_ + 2);
    const double hdr = 0.5 * dt / dr_;
    const double ht = 0.5 * dt;
    GasState l, r, r_prev;
    double ph, ph_prev;
    predict(i0, hdr, ht, l, r_prev, ph_prev);
    Flux f_prev;
    if (i0 == 0) {
      // Wall: zero mass and energy flux; the momentum flux is the pressure of the mirror problem.
      f_prev = {0.0, hllc(mirror(l), l, g_).mom, 0.0};
    } else {
      GasState ll, lr;
      double lph;
      predict(i0 - 1, hdr, ht, ll, lr, lph);
      f_prev = hllc(lr, l, g_);
    }
    double smax = 0.0;
    for (int i = i0 + 1; i <= i1; ++i) {
      predict(i, hdr, ht, l, r, ph);
      const Flux f = hllc(r_prev, l, g_);
      // w_[i] (cell i-1's old primitives) is not read again in this step.
      update(i - 1, dt, f_prev, f, ph_prev);
      smax = to_primitive(i - 1, smax);
      f_prev = f;
      r_prev = r;
      ph_prev = ph;
    }
    Flux f_last;
    if (i1 == n_ - 1) {
      f_last = {0.0, hllc(r_prev, mirror(r_prev), g_).mom, 0.0};
    } else {
      GasState rl, rr;
      double rph;
      predict(i1 + 1, hdr, ht, rl, rr, rph);
      f_last = hllc(r_prev, rl, g_);
    }
    update(i1, dt, f_prev, f_last, ph_prev);
    smax = to_primitive(i1, smax);
    // The quiet cells just outside the updated range stand for all the unchanged ones.
    if (i0 > 0) smax = std::max(smax, sound_speed(i0 - 1));
    if (i1 < n_ - 1) smax = std::max(smax, sound_speed(i1 + 1));
    smax_ = smax;
    set_ghosts();
    lo_ = i0;
    hi_ = i1;
    shrink_window();
  }

  int n_, a_;
  double g_, cfl_, dr_;
  double t_ = 0.0, smax_ = 0.0;
  int lo_ = 0, hi_ = 0;  // active window (cells that may change in the next step, before widening)
  long steps_ = 0;
  std::vector<double> rc_, geo_;        // cell centres, a / r_c
  std::vector<double> inv_vol_, area_;  // 1 / cell volume (per radian^a), face areas r^a
  std::vector<double> rho_, mom_, en_;  // conserved densities
  std::vector<GasState> w_;             // primitives with mirror ghost cells w_[0], w_[n+1]
  std::vector<double> inv_rho_;         // 1 / rho, indexed like w_
};

// Width of the window behind the shock foot searched for the post-shock peak, in mean sample
// spacings (the numerical shock spans 3-5 cells of this solver, a few spacings of particle data).
constexpr double kShockWindow = 8.0;

void validate_profile(const RadialProfile& prof, const char* who) {
  const size_t n = prof.r.size();
  if (n == 0 || prof.rho.size() != n || prof.v.size() != n || prof.p.size() != n) {
    throw std::invalid_argument(std::string(who) +
                                ": profile arrays must be non-empty and of equal size");
  }
}

}  // namespace

std::vector<RadialProfile> solve_radial(const RadialProblem& pb, const std::vector<double>& times) {
  validate(pb);
  std::vector<double> sorted = times;
  for (double t : sorted) {
    if (!(std::isfinite(t) && t >= 0.0)) {
      throw std::invalid_argument("solve_radial: times must be finite and >= 0");
    }
  }
  std::sort(sorted.begin(), sorted.end());
  RadialSolver solver(pb);
  std::vector<RadialProfile> out;
  out.reserve(sorted.size());
  for (double t : sorted) {
    solver.advance_to(t);
    out.push_back(solver.profile());
  }
  return out;
}

double shock_radius(const RadialProfile& prof, double p_ambient) {
  validate_profile(prof, "shock_radius");
  const auto& p = prof.p;
  const auto& r = prof.r;
  const int n = static_cast<int>(p.size());
  const double p_max = *std::max_element(p.begin(), p.end());
  const double foot_level =
      p_ambient + std::max(1e-3 * std::abs(p_ambient), 0.05 * (p_max - p_ambient));
  int foot = n - 1;
  while (foot >= 0 && !(p[foot] > foot_level)) --foot;
  if (foot < 0) return std::numeric_limits<double>::quiet_NaN();
  const double spacing = n > 1 ? (r.back() - r.front()) / (n - 1) : 0.0;
  const double window_end = r[foot] - kShockWindow * spacing;
  double p_peak = p[foot];
  for (int i = foot; i >= 0 && r[i] >= window_end; --i) p_peak = std::max(p_peak, p[i]);
  const double level = p_ambient + 0.5 * (p_peak - p_ambient);
  int i = n - 1;
  while (i > 0 && !(p[i] >= level)) --i;  // stops at the latest at the peak sample
  if (!(p[i] >= level)) return std::numeric_limits<double>::quiet_NaN();  // NaN in the data
  if (i == n - 1) return r[i];
  const double s = (p[i] - level) / (p[i] - p[i + 1]);
  return r[i] + s * (r[i + 1] - r[i]);
}

GasState sample(const RadialProfile& prof, double r) {
  validate_profile(prof, "sample");
  if (std::isnan(r)) throw std::invalid_argument("sample: r is NaN");
  const auto& x = prof.r;
  const size_t n = x.size();
  if (r <= x.front()) return {prof.rho.front(), prof.v.front(), prof.p.front()};
  if (r >= x.back()) return {prof.rho.back(), prof.v.back(), prof.p.back()};
  const size_t j = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), r) - x.begin());
  const size_t i = std::min(j, n - 1) - 1;
  const double s = (r - x[i]) / (x[i + 1] - x[i]);
  const auto lerp = [&](const std::vector<double>& f) { return f[i] + s * (f[i + 1] - f[i]); };
  return {lerp(prof.rho), lerp(prof.v), lerp(prof.p)};
}

}  // namespace cspm::exact
