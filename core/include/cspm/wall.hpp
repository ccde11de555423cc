// A solid slip wall: a point with a unit normal pointing into the gas, a finite or infinite
// extent, one or both faces active, and a motion law (wall_motion.hpp). Used by scenes, boundary
// treatments, the monitor and the outputs.
#pragma once

#include <cmath>
#include <cspm/types.hpp>
#include <cspm/wall_motion.hpp>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace cspm {

template <int Dim>
struct Wall {
  std::string name;  // unique in a run, a deck's [wall.NAME] (letters, digits, '_', '-')
  Vec<Dim> point = Vec<Dim>::Zero();   // a point on the wall (its centre when finite) at t = 0
  Vec<Dim> normal = Vec<Dim>::Zero();  // unit normal, pointing into the gas
  double half_extent = std::numeric_limits<double>::infinity();  // along the wall (Dim >= 2)
  bool two_sided = false;  // gas on both faces (a finite wall inside the gas)
  /// How a scene moves it: the name of a motion law (the "motion" family) and the values of
  /// its keys the scene chooses; a deck's [wall.NAME] motion and keys override them.
  std::string motion_law = "fixed";
  std::map<std::string, std::string> motion_keys;
  /// The law, made by the core from those before the run and shared by every copy of the
  /// wall; none: fixed.
  std::shared_ptr<WallMotion<Dim>> motion;
  /// Record the peak pressure next to this wall over time (summary.json, wall_pressure.csv).
  bool probe = false;
  /// Mirror ghost particles behind it (when the run uses them: [simulation] mirror_ghosts).
  bool mirror_ghosts = true;
  /// A symmetry plane (fixed, infinite, one-sided): the gas behind it is the mirror image of the
  /// gas in front, stood for by mirror ghosts; the core keeps only the particles in front.
  bool symmetry = false;

  /// Displacement of the wall at time t.
  Vec<Dim> shift(double t) const { return motion ? motion->shift(t) : Vec<Dim>::Zero(); }
  /// Wall velocity at time t.
  Vec<Dim> velocity_at(double t) const { return motion ? motion->velocity(t) : Vec<Dim>::Zero(); }
  /// Its velocity and start time if it moves at one velocity from a start time, or is fixed.
  std::optional<UniformMotion<Dim>> uniform() const {
    return motion ? motion->uniform() : std::optional(UniformMotion<Dim>{});
  }
  /// Signed distance of y from the wall plane at time t (> 0 on the side the normal points to).
  double distance(const Vec<Dim>& y, double t) const { return distance_at(y, shift(t)); }
  /// Distance of y's projection onto the wall plane from the wall's centre (0 in 1D).
  double lateral(const Vec<Dim>& y, double t) const { return lateral_at(y, shift(t)); }
  /// Whether y's projection lies on the wall, widened by `margin`.
  bool covers(const Vec<Dim>& y, double t, double margin = 0) const {
    return covers_at(y, shift(t), margin);
  }
  /// The same with the wall displaced by s = shift(t), for a caller asking at one t for many y.
  double distance_at(const Vec<Dim>& y, const Vec<Dim>& s) const {
    return normal.dot(y - point - s);
  }
  double lateral_at(const Vec<Dim>& y, const Vec<Dim>& s) const {
    const Vec<Dim> r = y - point - s;
    return (r - normal.dot(r) * normal).norm();
  }
  bool covers_at(const Vec<Dim>& y, const Vec<Dim>& s, double margin = 0) const {
    return std::isinf(half_extent) || lateral_at(y, s) <= half_extent + margin;
  }
  /// d[k] = distance_at(y_k, s), up to rounding, for the len points y_k of a Dim x len column-major
  /// array ys, in one loop that vectorises: to screen many points at once, with screen_tolerance.
  void distances_at(const double* ys, Index len, const Vec<Dim>& s, double* d) const {
    double q[Dim], n[Dim];
    for (int k = 0; k < Dim; ++k) {
      q[k] = point[k] + s[k];
      n[k] = normal[k];
    }
    for (Index i = 0; i < len; ++i) {
      double a = 0;
      for (int k = 0; k < Dim; ++k) a += n[k] * (ys[Dim * i + k] - q[k]);
      d[i] = a;
    }
  }
  /// A bound on how far distances_at may be from distance_at, for a point within `reach` of
  /// the wall displaced by s: many times the rounding of either (a few ulps of the coordinates).
  double screen_tolerance(const Vec<Dim>& s, double reach) const {
    return 1e-9 * (1 + point.cwiseAbs().sum() + s.cwiseAbs().sum() + std::abs(reach));
  }
  /// Whether a particle moving from y0 (time t0) to y1 (time t1) went through the wall.
  bool crossed(const Vec<Dim>& y0, double t0, const Vec<Dim>& y1, double t1) const {
    const double d0 = distance(y0, t0), d1 = distance(y1, t1);
    if (!two_sided) return d1 < 0 && covers(y1, t1);
    double f;
    return meets(d0, d1, f) && covers(y0 + f * (y1 - y0), t0 + f * (t1 - t0));
  }
  /// The same for a two-sided wall at one time, displaced by s, with d0 = distance_at(y0, s)
  /// (for a caller testing many y1 from one y0): the same result as crossed(y0, t, y1, t).
  bool crossed_at(const Vec<Dim>& y0, double d0, const Vec<Dim>& y1, const Vec<Dim>& s) const {
    double f;
    return meets(d0, distance_at(y1, s), f) && covers_at(y0 + f * (y1 - y0), s);
  }

 private:
  /// Whether a straight path from signed distance d0 to d1 crosses the plane, and where (f, the
  /// fraction of the path).
  static bool meets(double d0, double d1, double& f) {
    if ((d0 > 0) == (d1 > 0) || d0 == d1) return false;
    f = d0 / (d0 - d1);
    return true;
  }
};

}  // namespace cspm
