// Walls from the deck (wall_sections.hpp): [wall.NAME] sections applied to a scene's walls, and
// the check's description of every wall.
#include "wall_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/registry.hpp>
#include <sstream>
#include <stdexcept>

namespace cspm {

namespace {

constexpr const char* kPrefix = "wall.";

bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
}

/// A point or vector as text, "(x, y)", 6 significant digits.
template <int Dim>
std::string vec(const Vec<Dim>& v) {
  std::ostringstream o;
  o.precision(6);
  o << "(";
  for (int d = 0; d < Dim; ++d) o << (d ? ", " : "") << v[d];
  return o.str() + ")";
}

std::string list_text(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
  return "(" + s + ")";
}

template <int Dim>
Vec<Dim> vector_of(const Deck& deck, const std::string& section, const std::string& key,
                   const std::vector<double>& v) {
  if (v.size() != std::size_t(Dim))
    throw InputError(deck.where(section, key) + ": expected " + std::to_string(Dim) +
                     " numbers, got " + std::to_string(v.size()));
  Vec<Dim> out;
  for (int d = 0; d < Dim; ++d) out[d] = v[std::size_t(d)];
  return out;
}

/// A symmetry plane's section may not give it an extent, a second face, a motion or no ghosts.
void check_symmetry_keys(const Deck& deck, const std::string& section, const Params& p,
                         const std::string& law) {
  const auto no = [&](const char* key, bool bad, const char* why) {
    if (bad)
      throw InputError(deck.where(section, key) + ": a symmetry plane (type = symmetry) " + why);
  };
  no("half_extent", p.given("half_extent"), "is infinite: remove half_extent");
  no("two_sided", p.given("two_sided") && p.boolean("two_sided"), "is one-sided");
  no("motion", law != "fixed", "stands still: its motion is fixed");
  no("mirror_ghosts", p.given("mirror_ghosts") && !p.boolean("mirror_ghosts"),
     "is its mirror ghosts: remove mirror_ghosts = false");
  no("probe", p.given("probe") && p.boolean("probe"), "has no pressure to probe");
}

}  // namespace

ParamList wall_params(int dim) {
  ParamList p;
  const std::string n = std::to_string(dim);
  p.string("type", "wall",
           "wall: a solid slip wall; symmetry: a symmetry plane (fixed, infinite, one-sided, with "
           "mirror ghosts and no treatment unless named): only the particles in front of it are "
           "kept, the gas behind is their mirror image (docs/user/decks.md)")
      .choices({"wall", "symmetry"});
  p.reals("point", "",
          "A point on the wall (its centre when finite) at t = 0 [m], " + n +
              " numbers; required for a new wall");
  p.reals("normal", "",
          "Normal pointing into the gas, " + n + " numbers (normalised); required for a new wall");
  p.optional_real("half_extent",
                  "Half the wall's length (2D), the radius of its disc (3D) [m]; absent: infinite")
      .positive();
  p.boolean("two_sided", false, "Gas on both faces (a finite plate inside the gas)");
  p.string("motion", "",
           "Its motion law (`cspm plugins`, family motion), whose keys this section takes too; "
           "absent: the scene's (fixed for a new wall)");
  p.boolean("probe", false, "Record the peak pressure next to it (wall_pressure.csv)");
  p.boolean("mirror_ghosts", true,
            "Mirror ghost particles behind it (when [simulation] mirror_ghosts is on)");
  p.strings("treatments", "",
            "The boundary treatments that act on it, from [boundaries] list, or none; absent: "
            "every listed treatment");
  return p;
}

namespace {

/// The keys of wall w's section: the wall's own and its motion law's, whose defaults are the
/// scene's values where the law is the scene's.
ParamList section_params(int dim, const PluginEntry& law, const std::string& scene_law,
                         const std::map<std::string, std::string>& scene_keys) {
  ParamList p = wall_params(dim);
  for (ParamSpec spec : law.params.specs()) {
    if (p.find(spec.name))
      throw PluginError("motion law '" + law.name + "' (" + law.library + ") declares key '" +
                        spec.name + "', which is a wall's own");
    if (law.name == scene_law)
      if (const auto it = scene_keys.find(spec.name); it != scene_keys.end()) {
        spec.default_value = it->second;
        spec.is_optional = false;
      }
    p.add(std::move(spec));
  }
  return p;
}

/// A key of the section that neither the wall nor its law has, but another motion law does:
/// an error that says which law to choose.
void check_motion_keys(const Deck& deck, const std::string& section, const ParamList& specs,
                       const std::string& law, int dim) {
  const Registry& reg = Registry::instance();
  for (const auto& key : deck.keys(section)) {
    if (specs.find(key)) continue;
    for (const auto& other : reg.names("motion"))
      if (const PluginEntry* e = reg.find("motion", other);
          e && e->supports(dim) && e->params.find(key))
        throw InputError(deck.where(section, key) + ": '" + key + "' is a key of motion law '" +
                         other + "', and this wall's motion is '" + law +
                         "' (add motion = " + other + ")");
  }
}

}  // namespace

template <int Dim>
std::vector<std::vector<std::string>> apply_wall_sections(
    const Deck& deck, std::vector<Wall<Dim>>& walls, const std::vector<std::string>& treatments) {
  std::vector<std::string> scene_names;
  for (const auto& w : walls) {
    // A scene's fault, not the deck's: its walls must be addressable by [wall.NAME].
    if (!valid_name(w.name) || std::count(scene_names.begin(), scene_names.end(), w.name))
      throw std::logic_error("the scene's wall name '" + w.name +
                             "' is empty, repeated or not made of letters, digits, '_', '-'");
    scene_names.push_back(w.name);
  }
  std::vector<std::vector<std::string>> of(walls.size(), treatments);
  std::vector<bool> named(walls.size(), false);  // whether the deck gave the wall's treatments
  for (const auto& section : deck.sections()) {
    if (section.rfind(kPrefix, 0) != 0) continue;
    const std::string name = section.substr(std::string(kPrefix).size());
    const std::string at = deck.where(section);
    if (!valid_name(name))
      throw InputError(at + ": wall name '" + name +
                       "': use letters, digits, '_' and '-' only (no spaces)");
    if (std::none_of(walls.begin(), walls.end(), [&](const auto& w) { return w.name == name; })) {
      if (!deck.has(section, "point") || !deck.has(section, "normal")) {
        std::string msg =
            at + ": unknown wall '" + name + "'. The scene's walls are " + list_text(scene_names);
        const std::string near = closest_match(name, scene_names);
        if (!near.empty()) msg += ". Did you mean '" + near + "'?";
        throw InputError(msg + " (a new wall gives point and normal)");
      }
      walls.push_back(Wall<Dim>{});
      walls.back().name = name;
      of.push_back(treatments);
      named.push_back(false);
    }
  }
  // Every wall, with a section or not: its keys, then its motion law from them.
  for (std::size_t k = 0; k < walls.size(); ++k) {
    Wall<Dim>& w = walls[k];
    const std::string section = kPrefix + w.name;
    const auto given_law = deck.raw(section, "motion");
    const std::string law_name = given_law && !given_law->empty() ? *given_law : w.motion_law;
    const PluginEntry& law = Registry::instance().lookup(
        "motion", law_name, Dim,
        given_law ? deck.where(section, "motion")
                  : deck.path() + ": the scene's wall '" + w.name + "'");
    const ParamList specs = section_params(Dim, law, w.motion_law, w.motion_keys);
    check_motion_keys(deck, section, specs, law.name, Dim);
    const Params p = deck.params(section, specs);
    if (p.given("type")) w.symmetry = p.string("type") == "symmetry";
    if (w.symmetry) check_symmetry_keys(deck, section, p, law.name);
    if (p.given("point")) w.point = vector_of<Dim>(deck, section, "point", p.reals("point"));
    if (p.given("normal")) {
      const Vec<Dim> n = vector_of<Dim>(deck, section, "normal", p.reals("normal"));
      if (!(n.norm() > 0) || !std::isfinite(n.norm()))
        throw InputError(deck.where(section, "normal") + ": the normal must be a nonzero vector");
      w.normal = n / n.norm();
    }
    if (p.given("half_extent")) w.half_extent = p.real("half_extent");
    if (p.given("two_sided")) w.two_sided = p.boolean("two_sided");
    if (p.given("probe")) w.probe = p.boolean("probe");
    if (p.given("mirror_ghosts")) w.mirror_ghosts = p.boolean("mirror_ghosts");
    w.motion_law = law.name;
    try {
      w.motion = std::shared_ptr<WallMotion<Dim>>(
          Registry::instance().create<WallMotion, Dim>(law, p).release());
    } catch (const InputError& e) {
      // A law names the key at fault first ("start: ..."): point at its line where the deck has it.
      const std::string what = e.what(), key = what.substr(0, what.find(':'));
      const bool keyed = key.size() < what.size() && law.params.find(key) && deck.has(section, key);
      throw InputError((keyed ? deck.where(section, key) + what.substr(key.size())
                              : deck.where(section) + " (motion " + law.name + "): " + what));
    }
    if (p.given("treatments")) {
      named[k] = true;
      std::vector<std::string>& mine = of[k];
      mine.clear();
      for (const auto& t : p.strings("treatments")) {
        if (t == "none") continue;
        if (std::find(treatments.begin(), treatments.end(), t) == treatments.end()) {
          std::string msg = deck.where(section, "treatments") + ": treatment '" + t +
                            "' is not in [boundaries] list " + list_text(treatments);
          const std::string near = closest_match(t, treatments);
          if (!near.empty()) msg += ". Did you mean '" + near + "'?";
          throw InputError(msg);
        }
        if (std::find(mine.begin(), mine.end(), t) == mine.end()) mine.push_back(t);
      }
    }
  }
  // A symmetry plane is a plane of the flow, not a wall: no treatment unless it names one.
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].symmetry && !named[k]) of[k].clear();
  return of;
}

template <int Dim>
void check_gas_in_front(const Deck& deck, const Particles<Dim>& ps,
                        const std::vector<Wall<Dim>>& walls) {
  for (const Wall<Dim>& w : walls) {
    if (w.two_sided) continue;
    Index behind = 0, first = -1;
    for (Index i = 0; i < ps.n_owned; ++i)
      if (w.distance(ps.x.col(i), 0) < 0 && w.covers(ps.x.col(i), 0)) {
        if (behind++ == 0) first = i;
      }
    if (behind == 0) continue;
    const std::string section = kPrefix + w.name;
    std::ostringstream msg;
    msg << (deck.has_section(section) ? deck.where(section) : deck.where("scene", "type")) << ": "
        << behind << " of the scene's " << ps.n_owned << " particles start behind wall '" << w.name
        << "' (the first at " << vec<Dim>(ps.x.col(first))
        << "): the gas must be on the side its normal points to; move the wall, turn its "
           "normal round, or make it two_sided = true";
    throw InputError(msg.str());
  }
}

template <int Dim>
std::string describe_walls(const std::vector<Wall<Dim>>& walls,
                           const std::vector<std::vector<std::string>>& treatments, bool ghosts) {
  std::ostringstream s;
  s.precision(6);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Wall<Dim>& w = walls[k];
    if (w.symmetry) {
      s << "wall " << w.name << ": symmetry plane through " << vec<Dim>(w.point) << ", normal "
        << vec<Dim>(w.normal) << " (the gas in front kept, its mirror image behind); treatments "
        << (treatments[k].empty() ? std::string("none") : "");
      for (std::size_t t = 0; t < treatments[k].size(); ++t)
        s << (t ? " " : "") << treatments[k][t];
      s << "\n";
      continue;
    }
    s << "wall " << w.name << ": point " << vec<Dim>(w.point) << ", normal " << vec<Dim>(w.normal);
    if (std::isinf(w.half_extent))
      s << ", infinite";
    else
      s << ", half extent " << w.half_extent;
    s << (w.two_sided ? ", two-sided" : ", one-sided") << "; ";
    s << (w.motion ? w.motion->describe() : std::string("fixed"));
    s << "; mirror ghosts " << (ghosts && w.mirror_ghosts ? "on" : "off")
      << (w.probe ? "; probed" : "") << "; treatments "
      << (treatments[k].empty() ? std::string("none") : "");
    for (std::size_t t = 0; t < treatments[k].size(); ++t) s << (t ? " " : "") << treatments[k][t];
    s << "\n";
  }
  return s.str();
}

template std::vector<std::vector<std::string>> apply_wall_sections(const Deck&,
                                                                   std::vector<Wall<1>>&,
                                                                   const std::vector<std::string>&);
template std::vector<std::vector<std::string>> apply_wall_sections(const Deck&,
                                                                   std::vector<Wall<2>>&,
                                                                   const std::vector<std::string>&);
template std::vector<std::vector<std::string>> apply_wall_sections(const Deck&,
                                                                   std::vector<Wall<3>>&,
                                                                   const std::vector<std::string>&);
template void check_gas_in_front(const Deck&, const Particles<1>&, const std::vector<Wall<1>>&);
template void check_gas_in_front(const Deck&, const Particles<2>&, const std::vector<Wall<2>>&);
template void check_gas_in_front(const Deck&, const Particles<3>&, const std::vector<Wall<3>>&);
template std::string describe_walls(const std::vector<Wall<1>>&,
                                    const std::vector<std::vector<std::string>>&, bool);
template std::string describe_walls(const std::vector<Wall<2>>&,
                                    const std::vector<std::vector<std::string>>&, bool);
template std::string describe_walls(const std::vector<Wall<3>>&,
                                    const std::vector<std::vector<std::string>>&, bool);

}  // namespace cspm
