// Probe of the free explosion against the 1D radial finite-volume reference (METHOD.md section
// 7.5): shock radius along the axes and the diagonal, pressure errors along the x axis.
#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/exact/radial_euler.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>

namespace cspm {
namespace {

/// The last output time of summary.json's radial_probe, or nullptr.
const Json* last_sample(const Json& s) {
  const Json* rad = s.find("radial_probe");
  const Json* times = rad ? rad->find("times") : nullptr;
  return times && !times->items().empty() ? &times->items().back().second : nullptr;
}

double last_value(const Json& s, const char* key) {
  const Json* last = last_sample(s);
  const Json* v = last ? last->find(key) : nullptr;
  return v ? v->number() : NAN;
}

/// The rays, in the order of Sample::r_rays: the axes (x, y; and z in 3D), then the diagonal of
/// the box's first octant ((1, 1) / sqrt 2 in 2D, (1, 1, 1) / sqrt 3 in 3D).
constexpr const char* kRayKeys[] = {"shock_radius_x", "shock_radius_y", "shock_radius_z",
                                    "shock_radius_diagonal"};

/// How it measures, at each output time: the particles in a strip one spacing wide beside a ray
/// (2D: on its side in x, y >= 0; 3D: within one spacing of it) sorted by radius
/// form a profile; its shock radius uses the reference's definition (exact::shock_radius:
/// half-jump crossing below the post-shock peak). The pressure error is the mean of
/// |p - p_ref(r)| / p_ref(r) over the x-axis particles more than three smoothing lengths from the
/// reference shock (outside its smeared width). The reference is solved once, at the output
/// times (second order), on cells_per_spacing cells per particle spacing and at least 1000:
/// its own error then stays a fixed small fraction of the particles' (both are first order at
/// the shock), about 2 % of it at the decks' spacings (docs/validation/explosion_2d_free.md).
template <int Dim>
class ShockRadius : public Postprocessor<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.integer("cells_per_spacing", 32,
              "Cells of the radial reference per particle spacing (at least 1000 cells in all)")
        .min(1)
        .max(256);
    p.reals("bands", "",
            "Radii [m], ascending, splitting the x axis into bands: each band's share of the p "
            "error (summary.json: pressure_error_x_bands; the shares add up to the error)");
    return p;
  }

  explicit ShockRadius(const Params& p)
      : cells_per_spacing_(p.integer("cells_per_spacing")), bands_(p.reals("bands")) {
    if (!std::is_sorted(bands_.begin(), bands_.end()) ||
        std::adjacent_find(bands_.begin(), bands_.end()) != bands_.end())
      throw InputError("[postprocessor.shock_radius] bands: the radii must be ascending");
  }

  static std::vector<StudyColumn> study_columns() {
    return {
        {"probe_time", "the last output time the radial probe compared [s]",
         [](const Json& s) { return last_value(s, "t"); }},
        {"shock_radius_error",
         "largest |r_ray - r_ref| / r_ref over the axes and the diagonal at probe_time",
         [](const Json& s) {
           const double ref = last_value(s, "shock_radius_reference");
           const Json* last = last_sample(s);
           double worst = 0;  // NaN (an empty cell) if a ray found no shock
           for (const char* ray : kRayKeys) {
             if (last && !last->find(ray)) continue;  // shock_radius_z: 3D only
             const double e = std::abs(last_value(s, ray) - ref) / ref;
             worst = std::isnan(e) || e > worst ? e : worst;
             if (std::isnan(worst)) break;
           }
           return last ? worst : NAN;
         }},
        {"radial_p_error", "mean |p - p_ref| / p_ref along the x axis at probe_time",
         [](const Json& s) { return last_value(s, "pressure_mean_relative_error_x"); }},
    };
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    const auto gamma = ctx.eos.ideal_gamma();
    if (!ctx.scene.radial || !gamma) return;
    setup_ = *ctx.scene.radial;
    exact::RadialProblem pb;
    pb.r_max = setup_.r_max;
    pb.r0 = setup_.r0;
    pb.inner = setup_.inner;
    pb.outer = setup_.outer;
    pb.gamma = *gamma;
    pb.geometry = Dim - 1;
    const double cells = std::ceil(double(cells_per_spacing_) * pb.r_max / setup_.spacing);
    pb.cells = int(std::max(cells, 1000.0));  // below 2^31: the particle count is bounded
    cells_ = pb.cells;
    reference_ = exact::solve_radial(pb, ctx.output_times);
    active_ = true;
  }

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>&, double t, double,
               bool output_time) override {
    if (active_ && output_time) record(ps, t);
  }

  void state(StateArchive& a) override {
    a.each("samples", samples_, [&](Sample& s) {
      a.value("sample.t", s.t);
      a.value("sample.r_ref", s.r_ref);
      a.value("sample.p_ambient", s.p_ambient);
      a.value("sample.r_rays", s.r_rays);
      a.value("sample.p_rel_error", s.p_rel_error);
      a.value("sample.rho_rel_error", s.rho_rel_error);
      a.value("sample.particles_x", s.particles_x);
      a.value("sample.band_p_error", s.band_p_error);
      a.value("sample.band_particles", s.band_particles);
    });
  }

  void write(Json& summary, const std::string&) const override {
    if (!active_) return;
    Json j = Json::object();
    j.set("method",
          "reference: 1D radial MUSCL-Hancock/HLLC, " + std::to_string(cells_) +
              " cells; shock radius: half-jump crossing below the post-shock peak, along rays (a "
              "strip one spacing wide beside each); errors: mean |f - f_ref|/f_ref along the x "
              "axis outside 3 h of the shock");
    j.set("spacing", setup_.spacing);
    Json& times = j["times"] = Json::array();
    for (const auto& s : samples_) {
      Json& o = times.push(Json::object());
      o.set("t", s.t);
      o.set("shock_radius_reference", s.r_ref);
      for (std::size_t k = 0; k < s.r_rays.size(); ++k)
        o.set(kRayKeys[k + 1 == s.r_rays.size() ? 3 : k], s.r_rays[k]);
      double worst = 0;
      for (double r : s.r_rays) worst = std::max(worst, std::abs(r - s.r_ref));
      o.set("worst_radius_error_in_spacings", worst / setup_.spacing);
      o.set("pressure_mean_relative_error_x", s.p_rel_error);
      o.set("density_mean_relative_error_x", s.rho_rel_error);
      o.set("particles_compared_x", s.particles_x);
      if (bands_.empty()) continue;
      Json& bands = o["pressure_error_x_bands"] = Json::array();
      for (std::size_t b = 0; b <= bands_.size(); ++b) {
        Json& band = bands.push(Json::object());
        band.set("r_min", b ? bands_[b - 1] : 0.0);
        band.set("r_max", b < bands_.size() ? bands_[b] : setup_.r_max);
        band.set("particles", s.band_particles[b]);
        band.set("share", s.particles_x ? s.band_p_error[b] / double(s.particles_x) : NAN);
      }
    }
    summary.set("radial_probe", std::move(j));
  }

 private:
  struct Sample {
    double t = 0, r_ref = 0, p_ambient = 0;
    std::vector<double> r_rays;  // the axes, then the diagonal (kRayKeys without z in 2D)
    double p_rel_error = NAN, rho_rel_error = NAN;
    long particles_x = 0;
    std::vector<double> band_p_error;    // sum of |p - p_ref| / p_ref per band
    std::vector<double> band_particles;  // (a count; doubles for the state archive)
  };

  void record(const Particles<Dim>& ps, double t) {
    const auto ref = std::min_element(reference_.begin(), reference_.end(), [&](auto& a, auto& b) {
      return std::abs(a.t - t) < std::abs(b.t - t);
    });
    if (ref == reference_.end() || std::abs(ref->t - t) > 1e-9) return;
    Sample s;
    s.t = t;
    s.r_ref = exact::shock_radius(*ref, setup_.outer.p);
    s.p_ambient = setup_.outer.p;
    const double half = 0.5 * setup_.spacing;
    std::vector<Vec<Dim>> rays(Dim + 1, Vec<Dim>::Zero());
    for (int d = 0; d < Dim; ++d) {
      rays[std::size_t(d)][d] = 1;
      rays[Dim][d] = std::sqrt(1.0 / Dim);
    }
    for (std::size_t k = 0; k < rays.size(); ++k) {
      std::vector<std::pair<double, Index>> on;
      for (Index i = 0; i < ps.n_owned; ++i) {
        const Vec<Dim> y = ps.x.col(i);
        const double along = y.dot(rays[k]);
        // A strip one spacing wide on one side of the ray (in 2D; 3D: around it), so a lattice
        // row at half a spacing from an axis is taken once, not with its mirror: the side in the
        // quadrant x, y >= 0 (the y ray's clockwise side), so a quarter run has every strip.
        const double cross = rays[k][0] * y[1] - rays[k][1] * y[0];
        const double side = Dim == 2 ? (k == 1 ? -cross : cross) : 0.0;
        const bool in_strip =
            Dim == 2 ? side >= 0 && side < 2 * half : (y - along * rays[k]).norm() < 2 * half;
        if (along > 0 && in_strip) on.push_back({along, i});
      }
      std::sort(on.begin(), on.end());
      exact::RadialProfile prof;
      for (const auto& [r, i] : on) {
        prof.r.push_back(r);
        prof.rho.push_back(ps.rho[i]);
        prof.v.push_back(ps.v.col(i).dot(rays[k]));
        prof.p.push_back(ps.p[i]);
      }
      s.r_rays.push_back(prof.r.empty() ? NAN : exact::shock_radius(prof, setup_.outer.p));
      if (k != 0) continue;
      double ep = 0, er = 0;
      s.band_p_error.assign(bands_.size() + 1, 0.0);
      s.band_particles.assign(bands_.size() + 1, 0.0);
      for (const auto& [r, i] : on) {
        if (std::abs(r - s.r_ref) < 3 * ps.h[i]) continue;
        const exact::GasState g = exact::sample(*ref, r);
        const std::size_t band =
            std::size_t(std::upper_bound(bands_.begin(), bands_.end(), r) - bands_.begin());
        const double e = std::abs(ps.p[i] - g.p) / g.p;
        s.band_p_error[band] += e;
        s.band_particles[band] += 1;
        ep += e;
        er += std::abs(ps.rho[i] - g.rho) / g.rho;
        ++s.particles_x;
      }
      if (s.particles_x) {
        s.p_rel_error = ep / double(s.particles_x);
        s.rho_rel_error = er / double(s.particles_x);
      }
    }
    samples_.push_back(s);
  }

  long cells_per_spacing_;
  std::vector<double> bands_;  // the x axis's band edges [m]
  int cells_ = 0;
  bool active_ = false;  // the scene is radially symmetric and the gas ideal
  RadialSetup setup_;
  std::vector<exact::RadialProfile> reference_;
  std::vector<Sample> samples_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Postprocessor, ShockRadius, "shock_radius",
                     "Explosion against the 1D radial reference at the output times: shock radius "
                     "on the axes and the diagonal, p and rho errors (summary.json radial_probe)",
                     2, 3);

}  // namespace cspm
