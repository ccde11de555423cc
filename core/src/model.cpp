// Builds the model from a deck: core settings, then one plugin per family section ([kernel]
// type = ...) and the listed stabilizers/boundaries/postprocessors ([stabilizer.NAME]); rejects
// unknown sections.
#include "model.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cspm/errors.hpp>
#include <cspm/registry.hpp>
#include <cspm_internal/vtk_output.hpp>
#include <filesystem>

namespace cspm {

namespace {

/// The most frames a run writes (each is a file; [output] interval is checked against it).
constexpr long kMaxFrames = 100000;

ParamList simulation_params() {
  ParamList p;
  p.integer("dimension", std::nullopt, "Spatial dimension of the scene").min(1).max(3);
  p.real("t_end", std::nullopt, "End time [s]").positive();
  p.optional_real("dt", "Fixed time step [s] (give dt or cfl)").positive();
  p.optional_real("cfl", "CFL number: dt = cfl * min h / (c + |v|) (give dt or cfl)")
      .positive()
      .max(2);
  p.real("h_factor", 1.5, "Smoothing length h = h_factor * local particle spacing").positive();
  p.string("smoothing_length", "variable",
           "variable: h = h0 (rho0/rho)^(1/D) (METHOD.md section 6); constant: h = h0")
      .choices({"variable", "constant"});
  p.integer("max_steps", 100000000, "Stop after this many steps (status max_steps, exit 6)").min(1);
  p.string(
       "mirror_ghosts", "auto",
       "Mirror ghost particles behind walls, seen as neighbours (docs/user/models.md): on, off, "
       "auto (on in 2D and 3D, off in 1D)")
      .choices({"auto", "on", "off"});
  p.real("neighbour_skin", 0.15,
         "Verlet skin: neighbour candidates within (1 + skin) x support x h, searched again only "
         "when particles moved enough; 0: a full search at every rate evaluation")
      .min(0)
      .max(1);
  return p;
}

ParamList output_params() {
  ParamList p;
  p.string("dir", "", "Output folder (default: <deck name>_output; the -o option overrides)");
  p.reals("times", "", "Output times [s] (t_end is always written)").min(0);
  p.optional_real("interval", "Write a frame every interval seconds").positive();
  p.boolean("frames", true, "Write particles.pvd and .vtu frames");
  p.optional_real("checkpoint_interval",
                  "Write a checkpoint (DIR/checkpoint.cspm, replacing the last) every interval "
                  "seconds of simulated time; `cspm resume DIR` continues from it")
      .positive();
  p.optional_real("checkpoint_wall_minutes",
                  "Write a checkpoint every this many minutes of wall-clock time (as well)")
      .positive();
  p.string("encoding", "appended", "VTK encoding: appended (raw binary), binary (base64), ascii")
      .choices({"appended", "binary", "ascii"});
  std::vector<std::string> fields = frame_field_names();
  fields.push_back("all");
  p.strings("fields", "all",
            "The point data of the frames: velocity rho p u h m c flags id, extra (the fields "
            "plugins declared), or all; the positions are always written")
      .choices(fields);
  p.boolean("mirror_symmetry", false,
            "With symmetry planes: write the frames and final.csv as the full field, the kept "
            "particles and their mirror images (normal velocity reversed; an image through the "
            "planes of mask k has id + k x the scene's particle count)");
  return p;
}

ParamList verify_params() {
  ParamList p;
  p.reals("window", "",
          "x_min x_max of the exact comparison (default: the region the ends have not reached)");
  return p;
}

ParamList monitor_params() {
  ParamList p;
  p.real("max_speed_factor", 20,
         "Unstable when a particle is faster than this times the largest initial signal speed")
      .min(1);
  return p;
}

ParamList list_params(const std::string& what) {
  ParamList p;
  p.strings("list", "", "The " + what + " to apply, in order (empty: none)");
  return p;
}

struct Family {
  const char* family;
  const char* section;
  const char* default_name;  // nullptr: required
};
constexpr Family kFamilies[] = {{"scene", "scene", nullptr},
                                {"kernel", "kernel", "cubic_spline"},
                                {"neighbours", "neighbours", "cell_list"},
                                {"approximation", "approximation", "cspm"},
                                {"eos", "eos", "ideal_gas"},
                                {"integrator", "integrator", "euler"}};

template <template <int> class Iface, int Dim>
std::unique_ptr<Iface<Dim>> make(const Deck& deck, const std::string& section,
                                 const std::string& name, const std::string& where,
                                 std::vector<UsedPlugin>& used, internal::OrderedJson* resolved,
                                 const std::set<std::string>& extra = {}) {
  const auto& reg = Registry::instance();
  const auto& entry = reg.lookup(FamilyOf<Iface>::name, name, Dim, where);
  const Params params = deck.params(section, entry.params, extra);
  used.push_back({entry.family, entry.name, section, params.as_text()});
  if (resolved) {
    internal::OrderedJson values = internal::OrderedJson::object();
    if (extra.count("type")) values["type"] = entry.name;
    const internal::OrderedJson typed = typed_values(entry.params, params);  // outlives the loop
    for (const auto& [k, v] : typed.items()) values[k] = v;
    (*resolved)[section] = std::move(values);
  }
  try {
    return reg.create<Iface, Dim>(entry, params);
  } catch (const InputError& e) {
    throw InputError(deck.path() + ": " + e.what());
  } catch (const std::exception& e) {
    // Not the deck's fault as far as the plugin says: the library that failed is the news.
    throw PluginError(where + ": " + entry.family + " '" + entry.name + "' of " + entry.library +
                      " failed to start: " + e.what());
  } catch (...) {
    throw PluginError(where + ": " + entry.family + " '" + entry.name + "' of " + entry.library +
                      " failed to start with an exception that is no std::exception");
  }
}

/// An unknown section named like a plugin's or a wall's ([family.NAME]): the closest of the
/// registered names of that family, or the closest family (`[wal.right]`: [wall.right]).
void check_named_sections(const Deck& deck, const std::set<std::string>& known) {
  const std::vector<std::string> families{"wall", "stabilizer", "boundary", "postprocessor"};
  for (const auto& s : deck.sections()) {
    const auto dot = s.find('.');
    if (known.count(s) || dot == std::string::npos) continue;
    const std::string family = s.substr(0, dot), name = s.substr(dot + 1);
    if (std::find(families.begin(), families.end(), family) == families.end()) {
      const std::string near = closest_match(family, families);
      if (!near.empty())
        throw InputError(deck.where(s) + ": unknown section [" + s + "]. Did you mean [" + near +
                         "." + name + "]?");
      continue;
    }
    if (family == "wall") continue;  // wall names are checked with the scene's walls
    const auto valid = Registry::instance().names(family);
    std::string msg = deck.where(s) + ": unknown section [" + s + "]: no " + family + " '" + name +
                      "'. Valid " + family + " names: (" + join(valid) + ")";
    const std::string near = closest_match(name, valid);
    if (!near.empty()) msg += ". Did you mean [" + family + "." + near + "]?";
    throw InputError(msg);
  }
}

std::string type_of(const Deck& deck, const Family& f) {
  if (const auto t = deck.raw(f.section, "type")) return *t;
  if (!f.default_name && !deck.has_section(f.section)) {
    const std::string near = closest_match(f.section, deck.sections());
    if (!near.empty())
      throw InputError(deck.where(near) + ": unknown section [" + near + "]. Did you mean [" +
                       f.section + "]? (it names the " + f.family + " with its key 'type')");
  }
  if (!f.default_name)
    throw InputError(deck.path() + ": [" + std::string(f.section) +
                     "]: missing required key 'type' (which " + f.family + " to use)");
  return f.default_name;
}

}  // namespace

ParamList plugins_params() {
  ParamList p;
  p.strings("paths", "", "Extra folders to load plugin libraries (cspm_*.so) from");
  p.strings("libraries", "", "Extra plugin library files to load");
  return p;
}

internal::OrderedJson typed_values(const ParamList& specs, const Params& values) {
  internal::OrderedJson out = internal::OrderedJson::object();
  for (const auto& spec : specs.specs()) {
    const std::string& k = spec.name;
    if (spec.optional() && !values.given(k)) {
      out[k] = nullptr;
      continue;
    }
    switch (spec.type) {
      case ParamType::Real:
        out[k] = values.real(k);
        break;
      case ParamType::Integer:
        out[k] = values.integer(k);
        break;
      case ParamType::Boolean:
        out[k] = values.boolean(k);
        break;
      case ParamType::String:
        out[k] = values.string(k);
        break;
      case ParamType::RealList:
        out[k] = values.reals(k);
        break;
      case ParamType::StringList:
        out[k] = values.strings(k);
        break;
    }
  }
  return out;
}

Settings read_settings(const Deck& deck, internal::OrderedJson* resolved) {
  Settings s;
  // Each core section read, and recorded as the run will use it.
  const auto read = [&](const std::string& section, const ParamList& specs) {
    Params p = deck.params(section, specs);
    if (resolved) (*resolved)[section] = typed_values(specs, p);
    return p;
  };
  const Params sim = read("simulation", simulation_params());
  s.dimension = int(sim.integer("dimension"));
  s.t_end = sim.real("t_end");
  if (sim.given("dt") && sim.given("cfl"))  // both places named: one may be a --set
    throw InputError(deck.where("simulation", "dt") + " and " + deck.where("simulation", "cfl") +
                     ": give exactly one of 'dt' (fixed step) or 'cfl' (adaptive step); "
                     "--set simulation.dt= (or simulation.cfl=) removes the deck's");
  if (!sim.given("dt") && !sim.given("cfl"))
    throw InputError(deck.where("simulation") +
                     ": give one of 'dt' (fixed step) or 'cfl' (adaptive step)");
  s.max_steps = sim.integer("max_steps");
  if (sim.given("dt")) {
    s.dt = sim.real("dt");
    // A fixed step fixes the step count: too many is an error now, not a run that never ends.
    const double steps = std::ceil(s.t_end / *s.dt * (1 - 1e-12));
    if (steps > double(s.max_steps))
      throw InputError(deck.where("simulation", "dt") + ": dt = " + fmt::format("{:g}", *s.dt) +
                       " needs " + fmt::format("{:.3g}", steps) +
                       " steps to t_end = " + fmt::format("{:g}", s.t_end) +
                       ", more than max_steps = " + std::to_string(s.max_steps) +
                       "; expected dt >= " + fmt::format("{:.3g}", s.t_end / double(s.max_steps)) +
                       " (or a larger [simulation] max_steps)");
  }
  if (sim.given("cfl")) s.cfl = sim.real("cfl");
  s.h_factor = sim.real("h_factor");
  s.variable_h = sim.string("smoothing_length") == "variable";
  const std::string ghosts = sim.string("mirror_ghosts");
  s.mirror_ghosts = ghosts == "on" || (ghosts == "auto" && s.dimension > 1);
  s.neighbour_skin = sim.real("neighbour_skin");

  const Params out = read("output", output_params());
  s.output_dir = out.string("dir");
  if (s.output_dir.empty())
    s.output_dir = std::filesystem::path(deck.path()).stem().string() + "_output";
  s.output_times = out.reals("times");
  if (out.given("interval")) {
    // Counted before they are listed: a tiny interval is an error here, not a list that fills
    // the memory (or a loop that never ends once t + interval == t).
    const double frames = s.t_end / out.real("interval");
    if (frames > double(std::min<long>(kMaxFrames, s.max_steps)))
      throw InputError(
          deck.where("output", "interval") +
          ": interval = " + fmt::format("{:g}", out.real("interval")) + " would write " +
          fmt::format("{:.3g}", frames) + " frames up to t_end = " + fmt::format("{:g}", s.t_end) +
          ", more than " +
          (kMaxFrames <= s.max_steps ? "the " + std::to_string(kMaxFrames) + " a run may write"
                                     : "max_steps = " + std::to_string(s.max_steps) +
                                           " (a frame takes at least a step)") +
          "; expected an interval >= " +
          fmt::format("{:.3g}", s.t_end / double(std::min<long>(kMaxFrames, s.max_steps))));
    for (double t = out.real("interval"); t < s.t_end * (1 - 1e-12); t += out.real("interval"))
      s.output_times.push_back(t);
  }
  const auto late = std::remove_if(s.output_times.begin(), s.output_times.end(),
                                   [&](double t) { return t > s.t_end * (1 - 1e-12); });
  if (late != s.output_times.end())
    s.warnings.push_back(fmt::format("{}: {} output time(s) at or after t_end = {:g} ignored",
                                     deck.where("output", "times"), s.output_times.end() - late,
                                     s.t_end));
  s.output_times.erase(late, s.output_times.end());
  s.output_times.push_back(s.t_end);
  std::sort(s.output_times.begin(), s.output_times.end());
  s.output_times.erase(std::unique(s.output_times.begin(), s.output_times.end(),
                                   [](double a, double b) { return std::abs(a - b) < 1e-12; }),
                       s.output_times.end());
  s.frames = out.boolean("frames");
  s.encoding = out.string("encoding");
  s.fields = out.strings("fields");
  if (std::find(s.fields.begin(), s.fields.end(), "all") != s.fields.end()) s.fields.clear();
  s.mirror_symmetry = out.boolean("mirror_symmetry");
  if (out.given("checkpoint_interval")) s.checkpoint_interval = out.real("checkpoint_interval");
  if (out.given("checkpoint_wall_minutes"))
    s.checkpoint_wall_minutes = out.real("checkpoint_wall_minutes");

  s.window = read("verify", verify_params()).reals("window");
  if (!s.window.empty() && (s.window.size() != 2 || !(s.window[0] < s.window[1])))
    throw InputError(deck.where("verify", "window") + ": expected two numbers x_min < x_max");
  s.max_speed_factor = read("monitor", monitor_params()).real("max_speed_factor");
  if (resolved) (void)read("plugins", plugins_params());
  return s;
}

template <int Dim>
Model<Dim> Model<Dim>::build(const Deck& deck) {
  Model m;
  m.settings = read_settings(deck, &m.resolved);
  for (const auto& w : m.settings.warnings) spdlog::warn("{}", w);  // once, here
  std::set<std::string> known{"simulation", "output",      "verify",     "monitor",
                              "plugins",    "stabilizers", "boundaries", "postprocessors"};
  for (const auto& f : kFamilies) known.insert(f.section);
  auto build = [&]<template <int> class Iface>(const Family& f) {
    const std::string where =
        deck.has(f.section, "type") ? deck.where(f.section, "type") : deck.where(f.section);
    return make<Iface, Dim>(deck, f.section, type_of(deck, f), where, m.used, &m.resolved,
                            {"type"});
  };
  m.scene = build.template operator()<Scene>(kFamilies[0]);
  m.kernel = build.template operator()<Kernel>(kFamilies[1]);
  m.search = build.template operator()<NeighbourSearch>(kFamilies[2]);
  m.approximation = build.template operator()<Approximation>(kFamilies[3]);
  m.eos = build.template operator()<EquationOfState>(kFamilies[4]);
  m.integrator = build.template operator()<Integrator>(kFamilies[5]);
  const Params stabilizers = deck.params("stabilizers", list_params("stabilizers"));
  m.resolved["stabilizers"] = typed_values(list_params("stabilizers"), stabilizers);
  for (const auto& name : stabilizers.strings("list")) {
    if (name == "none") continue;
    known.insert("stabilizer." + name);
    m.stabilizers.push_back(make<Stabilizer, Dim>(
        deck, "stabilizer." + name, name, deck.where("stabilizers", "list"), m.used, &m.resolved));
  }
  const Params boundaries = deck.params("boundaries", list_params("boundary treatments"));
  m.resolved["boundaries"] = typed_values(list_params("boundary treatments"), boundaries);
  for (const auto& name : boundaries.strings("list")) {
    if (std::count(m.boundary_names.begin(), m.boundary_names.end(), name))
      throw InputError(deck.where("boundaries", "list") + ": boundary treatment '" + name +
                       "' is listed twice");
    m.boundary_names.push_back(name);
    known.insert("boundary." + name);
    m.boundaries.push_back(make<BoundaryTreatment, Dim>(
        deck, "boundary." + name, name, deck.where("boundaries", "list"), m.used, &m.resolved));
  }
  const Params postprocessors = deck.params("postprocessors", list_params("postprocessors"));
  if (deck.has("postprocessors", "list")) {
    m.postprocessors_listed = true;
    m.postprocessors = make_postprocessors(deck, postprocessors.strings("list"),
                                           deck.where("postprocessors", "list"), &m.resolved);
  }
  // Sections of stabilizers/boundaries/postprocessors not in the list are allowed (a --set of
  // the list switches them on; a scene's default postprocessors read theirs) but still checked,
  // so a typo there is caught too.
  // [wall.NAME] sections are checked against the scene's walls once the scene is built
  // (apply_wall_sections).
  for (const auto& section : deck.sections())
    if (section.rfind("wall.", 0) == 0) known.insert(section);
  for (const auto& section : deck.sections())
    for (const char* family : {"stabilizer", "boundary", "postprocessor"}) {
      const std::string prefix = std::string(family) + ".";
      if (section.rfind(prefix, 0) != 0 || known.count(section)) continue;
      if (const auto* e = Registry::instance().find(family, section.substr(prefix.size()))) {
        (void)deck.params(section, e->params);
        known.insert(section);
      }
    }
  check_named_sections(deck, known);
  deck.check_sections(known);
  return m;
}

template <int Dim>
std::vector<std::unique_ptr<Postprocessor<Dim>>> Model<Dim>::make_postprocessors(
    const Deck& deck, const std::vector<std::string>& names, const std::string& where,
    internal::OrderedJson* resolved) {
  std::vector<std::unique_ptr<Postprocessor<Dim>>> out;
  if (resolved) (*resolved)["postprocessors"] = {{"list", names}};
  // Not in summary.json's "plugins": each one's own part of summary.json says what it measured.
  std::vector<UsedPlugin> unlisted;
  for (const auto& name : names) {
    if (name == "none") continue;
    if (std::count(names.begin(), names.end(), name) > 1)
      throw InputError(where + ": postprocessor '" + name + "' is listed twice");
    out.push_back(
        make<Postprocessor, Dim>(deck, "postprocessor." + name, name, where, unlisted, resolved));
  }
  return out;
}

template struct Model<1>;
template struct Model<2>;
template struct Model<3>;

}  // namespace cspm
