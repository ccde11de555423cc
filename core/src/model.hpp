// The model a deck describes: the plugin objects of every family with their parameters, and the
// core's own settings ([simulation], [output], [verify], [monitor]). Built once per run.
#pragma once

#include <cspm/approximation.hpp>
#include <cspm/boundary.hpp>
#include <cspm/deck.hpp>
#include <cspm/eos.hpp>
#include <cspm/integrator.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/scene.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm_internal/json_text.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cspm {

/// A plugin as used by a run (for summary.json).
struct UsedPlugin {
  std::string family, name, section;
  std::map<std::string, std::string> params;
};

struct Settings {
  std::vector<std::string> warnings;  // about the deck, logged by Model::build (read twice)
  int dimension = 1;
  double t_end = 0;
  std::optional<double> dt, cfl;
  double h_factor = 1;
  bool variable_h = true;
  long max_steps = 0;
  bool mirror_ghosts = true;
  double neighbour_skin = 0;  // Verlet skin, relative to support x h (0: search every evaluation)
  // [output]
  std::string output_dir;
  std::vector<double> output_times;  // sorted, in (0, t_end]; t_end always included
  bool frames = true;
  std::string encoding;
  std::vector<std::string> fields;  // the frames' point data (frame_field_names())
  bool mirror_symmetry = false;     // frames and final.csv as the full field (symmetry planes)
  std::optional<double> checkpoint_interval;      // simulated seconds between checkpoints
  std::optional<double> checkpoint_wall_minutes;  // wall-clock minutes between checkpoints
  // [verify]
  std::vector<double> window;  // empty: automatic
  // [monitor]
  double max_speed_factor = 20;
};

/// Reads the core sections; the dimension is needed before the plugins can be built. With
/// `resolved`, adds each core section to it as an object of its keys after defaults, typed.
Settings read_settings(const Deck& deck, internal::OrderedJson* resolved = nullptr);

/// The parameters of [plugins] (load_plugins).
ParamList plugins_params();

/// A section's values after defaults as JSON of their types: reals, integers, booleans,
/// strings, lists as arrays; an optional value not given is null.
internal::OrderedJson typed_values(const ParamList& specs, const Params& values);

template <int Dim>
struct Model {
  Settings settings;
  std::unique_ptr<Scene<Dim>> scene;
  std::unique_ptr<Kernel<Dim>> kernel;
  std::unique_ptr<NeighbourSearch<Dim>> search;
  std::unique_ptr<Approximation<Dim>> approximation;
  std::unique_ptr<EquationOfState<Dim>> eos;
  std::unique_ptr<Integrator<Dim>> integrator;
  std::vector<std::unique_ptr<Stabilizer<Dim>>> stabilizers;
  std::vector<std::unique_ptr<BoundaryTreatment<Dim>>> boundaries;
  std::vector<std::string> boundary_names;  // of `boundaries`, in the list's order
  /// The deck's [postprocessors] list, built; with no list, the scene's default list is built
  /// by make_postprocessors once the scene is (postprocessors_listed false).
  std::vector<std::unique_ptr<Postprocessor<Dim>>> postprocessors;
  bool postprocessors_listed = false;
  std::vector<UsedPlugin> used;
  /// Every section the model read, in that order: its keys after defaults, typed (a plugin's
  /// section also has its "type"; summary.json's run.deck).
  internal::OrderedJson resolved = internal::OrderedJson::object();

  /// Builds every object the deck names; checks every section and key. Throws InputError.
  static Model build(const Deck& deck);
  /// The postprocessors `names`, with their [postprocessor.NAME] parameters; `where` is what an
  /// unknown name's error names (the list's file:line).
  /// With `resolved`, their list and sections are added to it.
  static std::vector<std::unique_ptr<Postprocessor<Dim>>> make_postprocessors(
      const Deck& deck, const std::vector<std::string>& names, const std::string& where,
      internal::OrderedJson* resolved = nullptr);
};

extern template struct Model<1>;
extern template struct Model<2>;
extern template struct Model<3>;

}  // namespace cspm
