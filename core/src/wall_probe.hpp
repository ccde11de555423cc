// Probe of the pressure on walls over time (issue 4): for each wall marked `probe`, the largest
// pressure of the particles within two local spacings of its face, at every step.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <string>
#include <vector>

#include "json_writer.hpp"

namespace cspm {

template <int Dim>
class WallPressureProbe {
 public:
  explicit WallPressureProbe(const std::vector<Wall<Dim>>& walls);
  bool active() const { return !walls_.empty(); }
  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t);
  /// wall_pressure.csv: t, then the peak pressure of each probed wall.
  std::string csv() const;
  void write(JsonWriter& j, const std::vector<Wall<Dim>>& walls) const;

 private:
  std::vector<std::size_t> walls_;  // indices of the probed walls
  std::vector<double> times_;
  std::vector<double> p_;  // [step * probed walls + probed wall]: no allocation per step
  std::vector<double> peak_, peak_t_;
  std::vector<Vec<Dim>> peak_x_;
};

}  // namespace cspm
