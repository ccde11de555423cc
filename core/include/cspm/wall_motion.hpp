// Wall motion law interface: where a wall is and how fast it moves at any time, prescribed
// (fixed, constant, table, harmonic) or driven by the gas's pressure on its faces (free_piston).
#pragma once

#include <cspm/json.hpp>
#include <cspm/state.hpp>
#include <cspm/types.hpp>
#include <limits>
#include <optional>
#include <string>

namespace cspm {

/// What the gas does to a wall at the end of a step, for a law that the gas moves (coupled()).
template <int Dim>
struct WallLoad {
  double t = 0;  // the end of the step
  /// Mean pressure of the particles in contact with each face (closer than one local spacing,
  /// projecting onto the wall): front, the side the normal points to; back, the other side (of
  /// a two-sided wall). NaN where no particle touches the face.
  double p_front = std::numeric_limits<double>::quiet_NaN();
  double p_back = std::numeric_limits<double>::quiet_NaN();
  Vec<Dim> normal = Vec<Dim>::Zero();  // the wall's unit normal, into the front gas
};

/// A wall moving at one velocity from a start time (infinite: not yet, or never): what probes
/// whose exact solution assumes such a motion ask of a law (WallMotion::uniform).
template <int Dim>
struct UniformMotion {
  Vec<Dim> velocity = Vec<Dim>::Zero();
  double start = std::numeric_limits<double>::infinity();
};

/// The calls, in order: shift and velocity at any time from 0 to the end of the step being
/// taken (by treatments, ghosts, the monitor, outputs: many times per step, from any thread, so
/// they must not change the law); after each completed step [t - dt, t], start(t) if the law
/// waits for the shock and it arrived, then advance(load) if coupled(); write at the end.
/// Every copy of a wall shares its law (Wall::motion). A law's state must be complete enough
/// that shift and velocity at times within the last completed step stay valid after advance.
template <int Dim>
class WallMotion {
 public:
  virtual ~WallMotion() = default;
  /// Displacement of the wall from its point at t = 0, at time t.
  virtual Vec<Dim> shift(double t) const = 0;
  /// Wall velocity at time t.
  virtual Vec<Dim> velocity(double t) const = 0;
  /// "moves at (0.5) m/s from t = 0 s", for `cspm check`.
  virtual std::string describe() const = 0;

  /// When the law waits for the incident shock: the pressure ratio that signals its arrival
  /// (a particle within 2h of the wall above ratio x its initial pressure); 0: it does not wait.
  virtual double shock_trigger() const { return 0; }
  /// The shock arrived at the end of the step ending at t (called once, when shock_trigger > 0).
  virtual void start(double /*t*/) {}

  /// Whether the gas moves the wall: the core then measures the load after each step.
  virtual bool coupled() const { return false; }
  /// After each completed step, for a coupled law: moves the wall on from load.t.
  virtual void advance(const WallLoad<Dim>& /*load*/) {}

  /// Its velocity and start time, if the law moves the wall at one velocity from a start time
  /// (or keeps it fixed): the exact reflection of a shock from a wall assumes that.
  virtual std::optional<UniformMotion<Dim>> uniform() const { return std::nullopt; }
  /// Adds its part to the wall's entry in summary.json's walls (`wall`, with its name) and
  /// writes its own files into output_dir, at the end of a run that writes files.
  virtual void write(Json& /*wall*/, const std::string& /*output_dir*/) const {}
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member (a start
  /// time, a coupled law's trajectory) a later step, shift, velocity or write depends on, in one
  /// order both ways (state.hpp). What the deck sets need not be: a restarted run builds the plugin
  /// from the same deck first.
  virtual void state(StateArchive& /*a*/) {}
};

}  // namespace cspm
