// Probe of voids (issue 29): at the output times, the largest empty disc (no particle, no wall
// inside) centred in the gas near given points, each finite wall's ends by default, in spacings.
#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm_internal/number_text.hpp>
#include <cspm_internal/point_text.hpp>
#include <limits>

namespace cspm {
namespace {

/// Candidate centres per spacing on the search grid: the grid's best centre is within
/// g / sqrt 2 of the true one (g = spacing / 16), so its disc's diameter is at most sqrt 2 g =
/// 0.09 spacings short; the local refinement below only enlarges it, never past the true one.
constexpr double kGridPerSpacing = 16;
/// Particles nearest a disc's centre whose volumes give its local spacing: a lattice's void is
/// bounded by 4 (square) or 3 (hexagonal); 6 takes the rim and its nearest neighbours.
constexpr std::size_t kLocal = 6;

/// Distance from y to the wall's face (a plane, or its part within half_extent of the centre)
/// at shift s, and whether y is behind a one-sided wall's face (in the solid, not in the gas).
template <int Dim>
double distance_to_wall(const Wall<Dim>& w, const Vec<Dim>& y, const Vec<Dim>& s, bool& behind) {
  const double d = w.distance_at(y, s);
  const bool covered = w.covers_at(y, s);
  behind = !w.two_sided && d < 0 && covered;
  const double past_end = covered ? 0.0 : w.lateral_at(y, s) - w.half_extent;
  return std::hypot(d, past_end);
}

/// The largest empty disc's diameter in spacings: for each point p, the largest r(c) =
/// min(distance from c to the nearest particle, distance from c to any wall's face) over the
/// centres c in the gas with |c - p| <= radius spacings: a grid of candidate centres, then a
/// compass search from the best of them (halving its step down to 1/4096 spacing). The nearest
/// particle comes from those within radius + kMargin spacings of p (exact whenever it is within
/// kMargin spacings of c; else all particles are searched). Each diameter is given in two units:
/// the run's spacing, and the local spacing: the mean (m / rho)^(1/dimension) of the kLocal
/// particles nearest the disc's centre (its rim), so that a gas expanded or compressed with its
/// particles (a lattice at any density: sqrt 2) is told from a hole in the particles.
template <int Dim>
class VoidProbe : public Postprocessor<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.string("points", "",
             "Points x,y (commas between the coordinates) near which voids are measured, "
             "separated by spaces; empty: the two ends of every finite wall");
    p.real("radius", 3.0,
           "How far from each point a disc's centre may be, in particle spacings (centres in "
           "the gas only: not behind a one-sided wall)")
        .min(0)
        .max(100);
    p.optional_real("spacing",
                    "The unit of the diameters [m]; unset: the median over the initial particles "
                    "of (m / rho)^(1/dimension), the lattice spacing");
    return p;
  }

  explicit VoidProbe(const Params& p) : radius_(p.real("radius")) {
    for (const auto& w : point_words(p.string("points")))
      points_.push_back(parse_point<Dim>(w, "[postprocessor.void_probe]", "points"));
    if (p.given("spacing")) {
      spacing_ = p.real("spacing");
      if (!(spacing_ > 0))
        throw InputError("[postprocessor.void_probe] spacing: must be positive, not " +
                         std::to_string(spacing_));
    }
  }

  static std::vector<StudyColumn> study_columns() {
    const auto last = [](const char* key) {
      return [key](const Json& s) {
        const Json* vp = s.find("void_probe");
        const Json* times = vp ? vp->find("times") : nullptr;
        if (!times || times->items().empty()) return double(NAN);
        const Json* d = times->items().back().second.find(key);
        return d ? d->number() : NAN;
      };
    };
    return {{"void_diameter",
             "the largest empty disc near the void probe's points (finite walls' ends) at the last "
             "output time [spacings]",
             last("largest_diameter")},
            {"void_diameter_local",
             "the same in the local spacing (m / rho)^(1/dimension) of the disc's rim",
             last("largest_diameter_local")}};
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    tips_ = points_.empty();
    if (tips_)
      for (const auto& w : ctx.walls) finite_ += std::isfinite(w.half_extent) ? 1 : 0;
    if ((points_.empty() && finite_ == 0) || spacing_ > 0) return;
    const Particles<Dim>& ps = ctx.particles;
    std::vector<double> s(std::size_t(ps.n_owned));
    for (Index i = 0; i < ps.n_owned; ++i)
      s[std::size_t(i)] = std::pow(ps.m[i] / ps.rho[i], 1.0 / Dim);
    if (s.empty()) return;
    std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(s.size() / 2), s.end());
    spacing_ = s[s.size() / 2];
  }

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t, double,
               bool output_time) override {
    if (output_time && spacing_ > 0 && (!points_.empty() || finite_ > 0)) record(ps, walls, t);
  }

  void state(StateArchive& a) override {
    a.value("spacing", spacing_);
    a.each("samples", samples_, [&](Sample& s) {
      a.value("sample.t", s.t);
      a.value("sample.points", s.points);
      a.value("sample.centres", s.centres);
      a.value("sample.diameters", s.diameters);
      a.value("sample.local", s.local);
    });
  }

  void write(Json& summary, const std::string&) const override {
    if (samples_.empty()) return;
    std::string radius;
    append_number(radius, radius_);
    Json j = Json::object();
    j.set("method",
          "largest disc with no particle centre inside and not crossing a wall, its centre in "
          "the gas within " +
              radius + " spacings of each point" +
              (tips_ ? " (the ends of the finite walls)" : "") +
              "; diameter: in spacings, at most 0.09 short; diameter_local: in the mean (m / "
              "rho)^(1/d) "
              "of the 6 particles nearest its centre");
    j.set("spacing", spacing_);
    Json& times = j["times"] = Json::array();
    for (const auto& s : samples_) {
      Json& o = times.push(Json::object());
      o.set("t", s.t);
      double worst = 0, worst_local = 0;
      Json& pts = o["points"] = Json::array();
      for (std::size_t k = 0; k < s.points.size(); ++k) {
        Json& q = pts.push(Json::object());
        q.set("point", std::vector<double>(s.points[k].data(), s.points[k].data() + Dim));
        q.set("diameter", s.diameters[k]);
        q.set("centre", std::vector<double>(s.centres[k].data(), s.centres[k].data() + Dim));
        q.set("diameter_local", s.local[k]);
        worst = std::max(worst, s.diameters[k]);
        worst_local = std::max(worst_local, s.local[k]);
      }
      o.set("largest_diameter", worst);
      o.set("largest_diameter_local", worst_local);
    }
    summary.set("void_probe", std::move(j));
  }

 private:
  static constexpr double kMargin = 4;  // spacings beyond radius_ of the particles searched

  struct Sample {
    double t = 0;
    std::vector<Vec<Dim>> points, centres;
    std::vector<double> diameters;  // in spacings
    std::vector<double> local;      // in the local spacing of the disc's rim
  };

  /// The points at time t: the deck's, or the ends of the finite walls where they are then. A
  /// symmetry plane bounds a disc as a wall does (its mirror particles are not counted).
  std::vector<Vec<Dim>> points_at(const std::vector<Wall<Dim>>& walls, double t) const {
    if (!tips_) return points_;
    std::vector<Vec<Dim>> out;
    for (const auto& w : walls) {
      if (!std::isfinite(w.half_extent)) continue;
      Vec<Dim> along = Vec<Dim>::Zero();  // the wall's direction in 2D: the normal turned
      along[0] = -w.normal[1];
      along[1] = w.normal[0];
      for (double side : {-1.0, 1.0}) {
        const Vec<Dim> end = w.point + w.shift(t) + side * w.half_extent * along;
        // An end behind a symmetry plane is the mirror image of one in front: not measured.
        if (std::none_of(walls.begin(), walls.end(),
                         [&](const Wall<Dim>& m) { return m.symmetry && m.distance(end, t) < 0; }))
          out.push_back(end);
      }
    }
    return out;
  }

  void record(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t) {
    Sample s;
    s.t = t;
    s.points = points_at(walls, t);
    std::vector<Vec<Dim>> shifts;
    for (const auto& w : walls) shifts.push_back(w.shift(t));
    const double reach = (radius_ + kMargin) * spacing_, margin = kMargin * spacing_;
    for (const Vec<Dim>& p : s.points) {
      std::vector<Index> near;
      for (Index i = 0; i < ps.n_owned; ++i)
        if ((ps.x.col(i) - p).norm() <= reach) near.push_back(i);
      // r(c): the empty radius at c, or -1 where c is not a centre in the gas near p.
      const auto empty_radius = [&](const Vec<Dim>& c) {
        if ((c - p).norm() > radius_ * spacing_ * (1 + 1e-12)) return -1.0;
        double r = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < walls.size(); ++k) {
          bool behind = false;
          r = std::min(r, distance_to_wall(walls[k], c, shifts[k], behind));
          if (behind) return -1.0;
        }
        double d2 = std::numeric_limits<double>::infinity();
        for (const Index i : near) d2 = std::min(d2, (ps.x.col(i) - c).squaredNorm());
        if (!(std::sqrt(d2) <= margin))
          for (Index i = 0; i < ps.n_owned; ++i) d2 = std::min(d2, (ps.x.col(i) - c).squaredNorm());
        return std::min(r, std::sqrt(d2));
      };
      const double g = spacing_ / kGridPerSpacing;
      const long n = long(std::ceil(radius_ * kGridPerSpacing));
      Vec<Dim> best_c = p;
      double best = -1;
      for (long a = -n; a <= n; ++a)
        for (long b = -n; b <= n; ++b) {
          Vec<Dim> c = p;
          c[0] += double(a) * g;
          c[1] += double(b) * g;
          const double r = empty_radius(c);
          if (r > best) {
            best = r;
            best_c = c;
          }
        }
      // Compass search: move to a better neighbour at the current step, else halve the step.
      int moves = 0;  // each move enlarges the disc; the cap only bounds a pathological walk
      for (double step = g / 2; step > spacing_ / 4096 && best >= 0 && moves < 100000; ++moves) {
        bool moved = false;
        for (int d = 0; d < Dim && !moved; ++d)
          for (double sign : {-1.0, 1.0}) {
            Vec<Dim> c = best_c;
            c[d] += sign * step;
            const double r = empty_radius(c);
            if (r > best) {
              best = r;
              best_c = c;
              moved = true;
              break;
            }
          }
        if (!moved) step /= 2;
      }
      s.centres.push_back(best_c);
      s.diameters.push_back(best >= 0 ? 2 * best / spacing_ : NAN);  // nan: no centre in the gas
      s.local.push_back(best >= 0 ? 2 * best / local_spacing(ps, best_c) : NAN);
    }
    samples_.push_back(std::move(s));
  }

  /// The mean (m / rho)^(1/Dim) of the kLocal particles nearest c.
  static double local_spacing(const Particles<Dim>& ps, const Vec<Dim>& c) {
    std::vector<std::pair<double, Index>> by_distance;
    for (Index i = 0; i < ps.n_owned; ++i)
      by_distance.push_back({(ps.x.col(i) - c).squaredNorm(), i});
    const std::size_t k = std::min(kLocal, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + std::ptrdiff_t(k),
                      by_distance.end());
    double sum = 0;
    for (std::size_t q = 0; q < k; ++q) {
      const Index i = by_distance[q].second;
      sum += std::pow(ps.m[i] / ps.rho[i], 1.0 / Dim);
    }
    return sum / double(k);
  }

  double radius_;
  double spacing_ = 0;
  std::vector<Vec<Dim>> points_;
  bool tips_ = false;  // no points given: the ends of the finite walls
  int finite_ = 0;     // finite walls of the run (when tips_)
  std::vector<Sample> samples_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Postprocessor, VoidProbe, "void_probe",
    "Largest empty disc (no particle, no wall inside) centred in the gas near given "
    "points, the finite walls' ends by default, at the output times, in spacings "
    "(summary.json void_probe)",
    2);

}  // namespace cspm
