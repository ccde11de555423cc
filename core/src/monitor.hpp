// Stability monitor (docs/developer/architecture.md): NaN/Inf, non-positive density or pressure,
// a particle behind a wall, speeds far above any signal speed. The first violation is reported.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cspm {

template <int Dim>
struct Instability {
  std::string reason;
  Index particle = -1;
  Vec<Dim> position = Vec<Dim>::Zero();
};

template <int Dim>
class StabilityMonitor {
 public:
  /// speed_factor times the largest initial signal speed max(c + |v|) is the speed limit.
  StabilityMonitor(const Particles<Dim>& initial, double speed_factor);
  /// The first violation among owned particles (lowest index), if any, after a step that moved
  /// them from `before` (their state at t0: positions and velocities) to ps (at t1).
  std::optional<Instability<Dim>> check(const Particles<Dim>& ps, const Particles<Dim>& before,
                                        const std::vector<Wall<Dim>>& walls, double t0,
                                        double t1) const;
  double speed_limit() const { return speed_limit_; }

 private:
  double speed_limit_;
};

}  // namespace cspm
