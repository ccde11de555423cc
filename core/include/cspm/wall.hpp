// A solid slip wall: a point with a unit normal pointing into the gas, a finite or infinite
// extent and a motion (velocity from a start time). Used by scenes and boundary treatments.
#pragma once

#include <cspm/types.hpp>
#include <limits>
#include <string>

namespace cspm {

template <int Dim>
struct Wall {
  std::string name;
  Vec<Dim> point = Vec<Dim>::Zero();   // a point on the wall at t = 0
  Vec<Dim> normal = Vec<Dim>::Zero();  // unit normal, pointing into the gas
  double half_extent = std::numeric_limits<double>::infinity();  // along the wall (Dim >= 2)
  Vec<Dim> velocity = Vec<Dim>::Zero();                          // once moving
  double start_time = std::numeric_limits<double>::infinity();   // when it starts to move

  /// Wall velocity at time t.
  Vec<Dim> velocity_at(double t) const { return t >= start_time ? velocity : Vec<Dim>::Zero(); }
  /// Signed distance of y from the wall plane at time t (> 0 on the gas side).
  double distance(const Vec<Dim>& y, double t) const {
    const double moved = t > start_time ? t - start_time : 0.0;
    return normal.dot(y - point - velocity * moved);
  }
};

}  // namespace cspm
