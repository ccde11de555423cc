// Postprocessor interface (OpenFOAM's function objects): a diagnostic named in the deck's
// [postprocessors] list, set up from the scene, shown the particles after each step, writing its
// part of summary.json and its own files at the end, and declaring its study.csv columns.
#pragma once

#include <cspm/eos.hpp>
#include <cspm/json.hpp>
#include <cspm/kernel.hpp>
#include <cspm/particles.hpp>
#include <cspm/scene.hpp>
#include <cspm/state.hpp>
#include <cspm/study_column.hpp>
#include <cspm/wall.hpp>
#include <map>
#include <string>
#include <vector>

namespace cspm {

/// What a postprocessor sees of the run when it is set up, before the first step.
template <int Dim>
struct PostprocessContext {
  const Particles<Dim>& particles;  // the initial state (after the stabilizers' set-up)
  const std::vector<Wall<Dim>>& walls;
  const SceneSetup<Dim>& scene;  // its exact or reference solution: scene.riemann, scene.radial
  const EquationOfState<Dim>& eos;
  double t_end;
  const std::vector<double>& output_times;  // sorted, t_end last
  const std::vector<double>& window;        // [verify] window: x_min x_max, or empty (automatic)
  std::string output_dir;                   // where the run writes its files
  const Kernel<Dim>& kernel;                // the run's kernel (to sample fields at points)
};

/// The calls, in order: initialize once; observe after every completed step; finish once when
/// the run stops (completed, unstable or failed), with the last good state; then write, only
/// when the run writes files. No call runs inside a parallel region, and the particles seen
/// are the owned ones (no ghosts). A postprocessor that finds nothing to do for the scene (no
/// exact solution, no wall of interest) writes nothing.
template <int Dim>
class Postprocessor {
 public:
  virtual ~Postprocessor() = default;
  virtual void initialize(const PostprocessContext<Dim>& /*ctx*/) {}
  /// After a completed step [t - dt, t]; `output_time` when t is one of the output times.
  virtual void observe(const Particles<Dim>& /*ps*/, const std::vector<Wall<Dim>>& /*walls*/,
                       double /*t*/, double /*dt*/, bool /*output_time*/) {}
  /// The run stopped at t_final with state ps.
  virtual void finish(const Particles<Dim>& /*ps*/, const std::vector<Wall<Dim>>& /*walls*/,
                      double /*t_final*/) {}
  /// Adds its part to summary.json (`summary` is the whole object; add a member, or extend one
  /// the core wrote, as "conservation") and writes its own files into output_dir.
  virtual void write(Json& /*summary*/, const std::string& /*output_dir*/) const {}
  /// Errors against an exact solution, printed by `cspm run` on its last line.
  virtual std::map<std::string, double> errors() const { return {}; }
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member a
  /// later step, finish, write or errors depends on, in one order both ways (state.hpp).
  /// What the deck sets need not be: a restarted run builds the plugin from the same deck first.
  virtual void state(StateArchive& /*a*/) {}
  // A plugin declares the columns it adds to study.csv with an optional
  //   static std::vector<StudyColumn> study_columns();
  // (like params()): every study has them, empty where a case has no such result.
};

}  // namespace cspm
