// 1D shock tube (METHOD.md section 7): regions with uniform states separated by edges, particles
// evenly spaced per region (count or spacing), optionally of equal mass; free or closed ends (a
// wall at each, which may move); a Riemann problem when there are two regions.
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/memory_limit.hpp>
#include <cspm/plugin.hpp>
#include <cspm/scene.hpp>
#include <cstdio>
#include <cstdlib>

namespace cspm {
namespace {

template <int Dim>
class ShockTube : public Scene<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.reals("edges", std::nullopt,
            "Region edges x_0 < x_1 < ... [m] (two regions: a Riemann problem)");
    p.reals("rho", std::nullopt, "Density of each region").positive();
    p.reals("p", std::nullopt, "Pressure of each region").positive();
    p.reals("v", "", "Velocity of each region (default 0)");
    p.reals("particles", "", "Particle count of each region (or of the first, with equal_mass)")
        .min(1);
    p.optional_real("spacing", "Particle spacing of the first region [m] (instead of particles)")
        .positive();
    p.boolean("equal_mass", false,
              "All particles of equal mass: the counts of later regions follow from the first");
    p.boolean("centred", false,
              "Particles at the centres of their intervals (false: Liu & Liu's layout, which "
              "leaves a gap of dx_L + dx_R at each inner edge)");
    p.string("ends", "free", "free: nothing beyond the outer particles; closed: a wall at each end")
        .choices({"free", "closed"});
    p.reals("wall_velocity", "0 0",
            "Velocity of the left and right end walls once they move [m/s]");
    p.strings(
        "wall_start", "shock shock",
        "When each end wall starts to move: 'shock' (when the incident shock arrives: a "
        "particle within 2h has p above wall_trigger_ratio x its initial p), 'never', or a time");
    p.real("wall_trigger_ratio", 1.5, "Pressure ratio that signals the shock's arrival at a wall")
        .positive();
    return p;
  }
  explicit ShockTube(const Params& p)
      : edges_(p.reals("edges")),
        rho_(p.reals("rho")),
        pres_(p.reals("p")),
        vel_(p.reals("v")),
        given_particles_(p.given("particles")),
        given_spacing_(p.given("spacing")),
        equal_mass_(p.boolean("equal_mass")),
        centred_(p.boolean("centred")),
        closed_(p.string("ends") == "closed"),
        wall_velocity_(p.reals("wall_velocity")),
        wall_start_(p.strings("wall_start")),
        trigger_ratio_(p.real("wall_trigger_ratio")) {
    if (wall_velocity_.size() != 2 || wall_start_.size() != 2)
      throw InputError("[scene] wall_velocity and wall_start: give two values (left, right end)");
    for (const auto& st : wall_start_) {
      char* end = nullptr;
      const double t = std::strtod(st.c_str(), &end);
      if (st != "shock" && st != "never" &&
          (end == st.c_str() || *end != '\0' || !(t >= 0) || !std::isfinite(t)))
        throw InputError("[scene] wall_start: '" + st + "' is not 'shock', 'never' or a time >= 0");
    }
    const std::size_t k = edges_.size() - 1;
    if (edges_.size() < 2) throw InputError("[scene] edges: give at least two edges");
    for (std::size_t i = 0; i < k; ++i)
      if (!(edges_[i] < edges_[i + 1]))
        throw InputError("[scene] edges: must be strictly increasing");
    auto check = [&](const std::vector<double>& v, const char* key) {
      if (v.size() != k)
        throw InputError(std::string("[scene] ") + key + ": expected " + std::to_string(k) +
                         " values (one per region between the edges), got " +
                         std::to_string(v.size()));
    };
    check(rho_, "rho");
    check(pres_, "p");
    if (vel_.empty()) vel_.assign(k, 0.0);
    check(vel_, "v");
    for (std::size_t i = 0; i < k; ++i)
      if (!(rho_[i] > 0) || !(pres_[i] > 0))
        throw InputError("[scene] rho and p must be > 0 in every region");
    if (given_particles_ == given_spacing_)
      throw InputError("[scene]: give exactly one of 'particles' (count per region) or 'spacing'");
    if (given_particles_) {
      counts_ = p.reals("particles");
      if (counts_.size() != k && !(equal_mass_ && counts_.size() == 1))
        throw InputError("[scene] particles: expected " + std::to_string(k) +
                         " counts (or one count with equal_mass = true)");
    } else {
      spacing_ = p.real("spacing");
    }
    // The particle count before anything is built: build() makes exactly this many (or stops
    // earlier on a region that does not divide).
    // Distances are squared (kernels, neighbour search): the tube must stay well inside the
    // range of a double.
    if (const double span = edges_.back() - edges_.front(); !(std::abs(span) < 1e150))
      throw InputError(fmt::format(
          "[scene] edges span {:g} m; expected edges within 1e150 of each other (distances are "
          "squared)",
          span));
    double total = 0, mass = 0;
    for (std::size_t r = 0; r < k; ++r) {
      const double len = edges_[r + 1] - edges_[r];
      const double count = r < counts_.size()                           ? counts_[r]
                           : r > 0 && (equal_mass_ || given_particles_) ? rho_[r] * len / mass
                                                                        : len / spacing_;
      if (r == 0) mass = rho_[0] * len / count;
      total += count;
    }
    check_particle_count(total, Dim,
                         given_particles_ ? "[scene] particles" : "[scene] spacing (with edges)");
  }

  SceneSetup<Dim> build(const SceneContext<Dim>& ctx) const override {
    const std::size_t k = edges_.size() - 1;
    // Particle count per region.
    std::vector<long> n(k);
    double mass = 0;
    for (std::size_t r = 0; r < k; ++r) {
      const double len = edges_[r + 1] - edges_[r];
      double count;
      if (given_particles_ && (r < counts_.size())) {
        count = counts_[r];
      } else if (given_particles_) {  // equal mass from the first region
        count = rho_[r] * len / mass;
      } else if (equal_mass_ && r > 0) {
        count = rho_[r] * len / mass;
      } else {
        count = len / spacing_;
      }
      n[r] = std::lround(count);
      if (n[r] < 1 || std::abs(count - double(n[r])) > 1e-6 * std::max(1.0, count))
        throw InputError("[scene]: region " + std::to_string(r) + " would hold " +
                         fmt::format("{:.6g}", count) +
                         " particles; choose counts or a spacing that "
                         "divide each region into a whole number of particles");
      if (r == 0) mass = rho_[0] * len / double(n[0]);
    }
    if (equal_mass_)
      for (std::size_t r = 0; r < k; ++r) {
        const double m = rho_[r] * (edges_[r + 1] - edges_[r]) / double(n[r]);
        if (std::abs(m - mass) > 1e-9 * mass)
          throw InputError(fmt::format(
              "[scene] equal_mass = true but region {} has particle mass {:.6g} != {:.6g} (the "
              "first region's); expected counts or edges that give every region that mass",
              r, m, mass));
      }
    long total = 0;
    for (long c : n) total += c;
    SceneSetup<Dim> s;
    auto& ps = s.particles;
    ps.resize(total);
    Index i = 0;
    // Liu & Liu's layout: the first region's particles start on its left edge, every later
    // region's one spacing after its left edge, so the last particle sits on the right edge.
    // That leaves a gap of dx_L + dx_R at each inner edge; centred = true puts every particle at
    // the centre of its own interval instead (gap (dx_L + dx_R) / 2, as inside a region).
    for (std::size_t r = 0; r < k; ++r) {
      const double a = edges_[r], dx = (edges_[r + 1] - a) / double(n[r]);
      const double offset = centred_ ? 0.5 : r == 0 ? 0.0 : 1.0;
      for (long q = 0; q < n[r]; ++q, ++i) {
        ps.x(0, i) = a + (double(q) + offset) * dx;
        ps.v(0, i) = vel_[r];
        ps.rho[i] = rho_[r];
        ps.m[i] = rho_[r] * dx;
        ps.u[i] = ctx.eos->internal_energy(rho_[r], pres_[r]);
        ps.h[i] = ctx.h_factor * dx;
      }
    }
    for (std::size_t r = 1; r < k; ++r) {
      const double edge = edges_[r];
      Discontinuity<Dim> d;
      d.distance = [edge](const Vec<Dim>& y) { return y[0] - edge; };
      d.rho_in = rho_[r - 1];
      d.rho_out = rho_[r];
      d.u_in = ctx.eos->internal_energy(rho_[r - 1], pres_[r - 1]);
      d.u_out = ctx.eos->internal_energy(rho_[r], pres_[r]);
      d.spacing_in = (edge - edges_[r - 1]) / double(n[r - 1]);
      d.spacing_out = (edges_[r + 1] - edge) / double(n[r]);
      s.discontinuities.push_back(d);
    }
    if (closed_)
      for (int side = 0; side < 2; ++side) {
        Wall<Dim> w;
        w.name = side == 0 ? "left" : "right";
        w.point[0] = side == 0 ? edges_.front() : edges_.back();
        w.normal[0] = side == 0 ? 1.0 : -1.0;
        char velocity[32], ratio[32];  // exact: %.17g reads back to the same double
        std::snprintf(velocity, sizeof velocity, "%.17g", wall_velocity_[std::size_t(side)]);
        std::snprintf(ratio, sizeof ratio, "%.17g", trigger_ratio_);
        w.motion_law = "constant";
        w.motion_keys = {{"velocity", velocity},
                         {"start", wall_start_[std::size_t(side)]},
                         {"trigger_ratio", ratio}};
        w.probe = true;
        s.walls.push_back(w);
      }
    if (k == 2) {
      RiemannSetup rs;
      rs.left = {rho_[0], vel_[0], pres_[0]};
      rs.right = {rho_[1], vel_[1], pres_[1]};
      rs.x0 = edges_[1];
      rs.x_min = ps.x(0, 0);
      rs.x_max = ps.x(0, total - 1);
      s.riemann = rs;
    }
    // The order of their parts in summary.json.
    s.postprocessors = {"reflection_probe", "wall_pressure", "exact_riemann", "wall_work"};
    return s;
  }

 private:
  std::vector<double> edges_, rho_, pres_, vel_, counts_;
  bool given_particles_, given_spacing_, equal_mass_, centred_;
  double spacing_ = 0;
  bool closed_;
  std::vector<double> wall_velocity_;
  std::vector<std::string> wall_start_;
  double trigger_ratio_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Scene, ShockTube, "shock_tube",
                     "1D tube of uniform regions, free or closed ends (the paper's section 7.1)",
                     1);

}  // namespace cspm
