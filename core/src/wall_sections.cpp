// Walls from the deck (wall_sections.hpp): [wall.NAME] sections applied to a scene's walls, and
// the check's description of every wall.
#include "wall_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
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
void check_symmetry_keys(const Deck& deck, const std::string& section, const Params& p) {
  const auto no = [&](const char* key, bool bad, const char* why) {
    if (bad)
      throw InputError(deck.where(section, key) + ": a symmetry plane (type = symmetry) " + why);
  };
  no("half_extent", p.given("half_extent"), "is infinite: remove half_extent");
  no("two_sided", p.given("two_sided") && p.boolean("two_sided"), "is one-sided");
  no("velocity", p.given("velocity"), "stands still: remove velocity");
  no("start", p.given("start") && p.string("start") != "never", "stands still: remove start");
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
  p.optional_real("half_extent", "Half the wall's length (2D) or side (3D) [m]; absent: infinite")
      .positive();
  p.boolean("two_sided", false, "Gas on both faces (a finite plate inside the gas)");
  p.reals("velocity", "", "Velocity once it moves [m/s], " + n + " numbers");
  p.string("start", "never",
           "When it starts to move: 'never', 'shock' (when the incident shock arrives: a "
           "particle within 2h has p above trigger_ratio x its initial p), or a time [s]");
  p.real("trigger_ratio", 1.5, "Pressure ratio that signals the shock's arrival (start = shock)")
      .positive();
  p.boolean("probe", false, "Record the peak pressure next to it (wall_pressure.csv)");
  p.boolean("mirror_ghosts", true,
            "Mirror ghost particles behind it (when [simulation] mirror_ghosts is on)");
  p.strings("treatments", "",
            "The boundary treatments that act on it, from [boundaries] list, or none; absent: "
            "every listed treatment");
  return p;
}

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
  const ParamList specs = wall_params(Dim);
  for (const auto& section : deck.sections()) {
    if (section.rfind(kPrefix, 0) != 0) continue;
    const std::string name = section.substr(std::string(kPrefix).size());
    const std::string at = deck.where(section);
    if (!valid_name(name))
      throw InputError(at + ": wall name '" + name +
                       "': use letters, digits, '_' and '-' only (no spaces)");
    const Params p = deck.params(section, specs);
    auto it =
        std::find_if(walls.begin(), walls.end(), [&](const auto& w) { return w.name == name; });
    if (it == walls.end()) {
      if (!p.given("point") || !p.given("normal")) {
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
      it = walls.end() - 1;
    }
    Wall<Dim>& w = *it;
    std::vector<std::string>& mine = of[std::size_t(it - walls.begin())];
    if (p.given("type")) w.symmetry = p.string("type") == "symmetry";
    if (w.symmetry) check_symmetry_keys(deck, section, p);
    if (p.given("point")) w.point = vector_of<Dim>(deck, section, "point", p.reals("point"));
    if (p.given("normal")) {
      const Vec<Dim> n = vector_of<Dim>(deck, section, "normal", p.reals("normal"));
      if (!(n.norm() > 0) || !std::isfinite(n.norm()))
        throw InputError(deck.where(section, "normal") + ": the normal must be a nonzero vector");
      w.normal = n / n.norm();
    }
    if (p.given("half_extent")) w.half_extent = p.real("half_extent");
    if (p.given("two_sided")) w.two_sided = p.boolean("two_sided");
    if (p.given("velocity"))
      w.velocity = vector_of<Dim>(deck, section, "velocity", p.reals("velocity"));
    if (p.given("start")) {
      const std::string& s = p.string("start");
      w.start_on_shock = s == "shock";
      w.start_time = std::numeric_limits<double>::infinity();
      if (s != "shock" && s != "never") {
        std::size_t used = 0;
        double t = -1;
        try {
          t = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || !(t >= 0) || !std::isfinite(t))
          throw InputError(deck.where(section, "start") + ": '" + s +
                           "' is not 'never', 'shock' or a time >= 0");
        w.start_time = t;
      }
    }
    if (p.given("trigger_ratio")) w.trigger_ratio = p.real("trigger_ratio");
    if (p.given("probe")) w.probe = p.boolean("probe");
    if (p.given("mirror_ghosts")) w.mirror_ghosts = p.boolean("mirror_ghosts");
    if (p.given("treatments")) {
      named[std::size_t(it - walls.begin())] = true;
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
std::string describe_walls(const std::vector<Wall<Dim>>& walls,
                           const std::vector<std::vector<std::string>>& treatments, bool ghosts) {
  std::ostringstream s;
  s.precision(6);
  const auto vec = [&](const Vec<Dim>& v) {
    std::ostringstream o;
    o.precision(6);
    o << "(";
    for (int d = 0; d < Dim; ++d) o << (d ? ", " : "") << v[d];
    return o.str() + ")";
  };
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Wall<Dim>& w = walls[k];
    if (w.symmetry) {
      s << "wall " << w.name << ": symmetry plane through " << vec(w.point) << ", normal "
        << vec(w.normal) << " (the gas in front kept, its mirror image behind); treatments "
        << (treatments[k].empty() ? std::string("none") : "");
      for (std::size_t t = 0; t < treatments[k].size(); ++t)
        s << (t ? " " : "") << treatments[k][t];
      s << "\n";
      continue;
    }
    s << "wall " << w.name << ": point " << vec(w.point) << ", normal " << vec(w.normal);
    if (std::isinf(w.half_extent))
      s << ", infinite";
    else
      s << ", half extent " << w.half_extent;
    s << (w.two_sided ? ", two-sided" : ", one-sided") << "; ";
    if (w.velocity.isZero() || (std::isinf(w.start_time) && !w.start_on_shock))
      s << "fixed";
    else
      s << "moves at " << vec(w.velocity) << " m/s from "
        << (std::isfinite(w.start_time) ? "t = " + std::to_string(w.start_time) + " s"
                                        : "the shock's arrival");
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
template std::string describe_walls(const std::vector<Wall<1>>&,
                                    const std::vector<std::vector<std::string>>&, bool);
template std::string describe_walls(const std::vector<Wall<2>>&,
                                    const std::vector<std::vector<std::string>>&, bool);
template std::string describe_walls(const std::vector<Wall<3>>&,
                                    const std::vector<std::vector<std::string>>&, bool);

}  // namespace cspm
