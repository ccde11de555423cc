// 2D (3D) explosion (METHOD.md section 7.5): a high-pressure disk (ball) in low-pressure gas on a
// square (cubic) or hex lattice, closed by slip walls, with an optional infinite or finite wall.
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/memory_limit.hpp>
#include <cspm/plugin.hpp>
#include <cspm/scene.hpp>

namespace cspm {
namespace {

template <int Dim>
class Explosion : public Scene<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("radius", 0.6, "Radius of the high-pressure disk [m]").positive();
    p.real("rho_in", 1.0, "Density inside the disk").positive();
    p.real("p_in", 1.0, "Pressure inside the disk").positive();
    p.real("rho_out", 0.25, "Density outside").positive();
    p.real("p_out", 0.1795, "Pressure outside").positive();
    p.real("spacing", 0.031, "Lattice spacing [m] (0.031: about 9200 particles in the box)")
        .positive();
    p.string("lattice", "square", "Particle lattice: square, or hex (2D)")
        .choices({"square", "hex"});
    p.real("half_width", 1.5, "The box [-half_width, half_width]^D, closed by slip walls [m]")
        .positive();
    p.string("wall", "none",
             "none; infinite: a wall at x = wall_x across the box, gas on its left only; finite: a "
             "plate at x = wall_x, gas on both sides: a segment |y| <= wall_half_length (2D), a "
             "disc y^2 + z^2 <= wall_half_length^2 (3D)")
        .choices({"none", "infinite", "finite"});
    p.real("wall_x", 0.7, "Position of the wall [m]");
    p.real("wall_half_length", 0.2,
           "Half the length of the finite wall (2D), the radius of its disc (3D) [m]")
        .positive();
    p.strings("symmetry", "",
              "Symmetry planes through the centre, by their normal's axis: x (the plane x = 0, "
              "wall xsym), y (ysym), z (zsym); the run keeps the positive side (x y: a quarter). "
              "With a wall, y (and z) only")
        .choices({"x", "y", "z"});
    return p;
  }
  explicit Explosion(const Params& p)
      : radius_(p.real("radius")),
        in_{p.real("rho_in"), 0, p.real("p_in")},
        out_{p.real("rho_out"), 0, p.real("p_out")},
        spacing_(p.real("spacing")),
        half_width_(p.real("half_width")),
        hex_(p.string("lattice") == "hex"),
        wall_(p.string("wall")),
        wall_x_(p.real("wall_x")),
        wall_half_length_(p.real("wall_half_length")),
        symmetry_(p.strings("symmetry")) {
    if (hex_ && Dim != 2) throw InputError("[scene] lattice = hex is 2D only; use square");
    if (radius_ >= half_width_) throw InputError("[scene] radius must be < half_width");
    if (wall_ != "none" && !(std::abs(wall_x_) < half_width_))
      throw InputError("[scene] wall_x must lie inside the box (|wall_x| < half_width)");
    // The lattice's size before it is built (and before its counts are cast to long).
    const double sy = hex_ ? spacing_ * std::sqrt(3.0) / 2 : spacing_;
    check_particle_count(
        std::pow(2 * std::floor(half_width_ / spacing_), Dim - 1) * 2 *
            std::floor(half_width_ / sy),
        Dim, fmt::format("[scene] spacing = {:g}, half_width = {:g}", spacing_, half_width_));
    for (const auto& a : symmetry_) {
      if (std::count(symmetry_.begin(), symmetry_.end(), a) > 1)
        throw InputError("[scene] symmetry: '" + a + "' is given twice");
      if (a[0] - 'x' >= Dim)
        throw InputError("[scene] symmetry = " + a + ": no such axis in " + std::to_string(Dim) +
                         "D");
      if (a == "x" && wall_ != "none")
        throw InputError(
            "[scene] symmetry = x: the wall at x = wall_x breaks the symmetry about "
            "x = 0 (with a wall: y, z)");
      if (a == "x" && hex_)
        throw InputError(
            "[scene] symmetry = x: the hex lattice has particles on x = 0 (use "
            "lattice = square)");
    }
  }

  SceneSetup<Dim> build(const SceneContext<Dim>& ctx) const override {
    SceneSetup<Dim> s;
    // Lattice symmetric about every axis: coordinates (k + 1/2) s, no particle on an axis; the
    // hexagonal lattice's rows alternate their offset symmetrically about y = 0.
    const double s0 = spacing_, sy = hex_ ? s0 * std::sqrt(3.0) / 2 : s0;
    const double cell_volume = std::pow(s0, Dim - 1) * sy;
    const long nx = long(std::floor(half_width_ / s0)), ny = long(std::floor(half_width_ / sy));
    std::vector<Vec<Dim>> pos;
    std::vector<long> idx(Dim, -nx);
    idx[1] = -ny;
    while (true) {
      Vec<Dim> y;
      const long row = idx[1] >= 0 ? idx[1] : -idx[1] - 1;
      const double off = hex_ && row % 2 == 1 ? 0.5 : 0.0;
      y[0] = (double(idx[0]) + 0.5 + off) * s0;
      y[1] = (double(idx[1]) + 0.5) * sy;
      for (int d = 2; d < Dim; ++d) y[d] = (double(idx[std::size_t(d)]) + 0.5) * s0;
      if (keep(y)) pos.push_back(y);
      int d = 0;
      for (; d < Dim; ++d) {
        const long hi = (d == 1 ? ny : nx) - 1 - (d == 0 && off > 0 ? 1 : 0);
        if (++idx[std::size_t(d)] <= hi) break;
        idx[std::size_t(d)] = d == 1 ? -ny : -nx;
      }
      if (d == Dim) break;
    }
    auto& ps = s.particles;
    ps.resize(Index(pos.size()));
    const double u_in = ctx.eos->internal_energy(in_.rho, in_.p);
    const double u_out = ctx.eos->internal_energy(out_.rho, out_.p);
    for (Index i = 0; i < ps.size(); ++i) {
      ps.x.col(i) = pos[std::size_t(i)];
      const bool inside = pos[std::size_t(i)].norm() < radius_;
      ps.rho[i] = inside ? in_.rho : out_.rho;
      ps.u[i] = inside ? u_in : u_out;
      ps.m[i] = ps.rho[i] * cell_volume;
      ps.h[i] = ctx.h_factor * s0;
    }
    const double r0 = radius_;
    Discontinuity<Dim> disc;
    disc.distance = [r0](const Vec<Dim>& y) { return y.norm() - r0; };
    disc.rho_in = in_.rho;
    disc.rho_out = out_.rho;
    disc.u_in = u_in;
    disc.u_out = u_out;
    disc.spacing_in = disc.spacing_out = s0;
    s.discontinuities.push_back(disc);
    // The box: one slip wall per face, normals inward; an infinite wall replaces the face x = +L.
    for (int d = 0; d < Dim; ++d)
      for (int side = 0; side < 2; ++side) {
        if (d == 0 && side == 1 && wall_ == "infinite") continue;
        Wall<Dim> w;
        w.name = std::string(1, "xyz"[d]) + (side ? "hi" : "lo");
        w.point[d] = side ? half_width_ : -half_width_;
        w.normal[d] = side ? -1.0 : 1.0;
        s.walls.push_back(w);
      }
    if (wall_ != "none") {
      Wall<Dim> w;
      w.name = wall_ == "finite" ? "plate" : "wall";
      w.point[0] = wall_x_;
      w.normal[0] = -1.0;  // gas on its left (and, when finite, on both sides)
      w.probe = true;
      if (wall_ == "finite") {
        w.half_extent = wall_half_length_;
        w.two_sided = true;
      }
      s.walls.push_back(w);
    } else {
      s.radial = RadialSetup{in_, out_, radius_, half_width_, s0};
    }
    // The symmetry planes through the centre: the core keeps the particles in front of them.
    for (const auto& a : symmetry_) {
      Wall<Dim> w;
      w.name = a + "sym";
      w.normal[a[0] - 'x'] = 1.0;
      w.symmetry = true;
      s.walls.push_back(w);
    }
    s.postprocessors = {"shock_radius", "wall_pressure", "wall_work"};
    if (Dim == 2) s.postprocessors.push_back("void_probe");  // 2D only: voids at a plate's ends
    return s;
  }

 private:
  /// Lattice points kept: inside the box, left of an infinite wall, clear of a finite one. Only
  /// points within 0.05 spacings of a wall go: dropping a whole column would leave a void next
  /// to the wall, and CSPM feels no force across a void.
  bool keep(const Vec<Dim>& y) const {
    if (wall_ == "infinite" && y[0] > wall_x_ - 0.05 * spacing_) return false;
    // The plate covers the points whose distance from the x axis is within its half length
    // (Wall::covers: a segment in 2D, a disc in 3D).
    if (wall_ == "finite" && std::abs(y[0] - wall_x_) < 0.05 * spacing_ &&
        y.tail(Dim - 1).norm() <= wall_half_length_ + 0.05 * spacing_)
      return false;
    return true;
  }

  double radius_;
  exact::GasState in_, out_;
  double spacing_, half_width_;
  bool hex_;
  std::string wall_;
  double wall_x_, wall_half_length_;
  std::vector<std::string> symmetry_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Scene, Explosion, "explosion",
                     "Cylindrical (spherical) explosion in a closed box, optional wall (sec. 7.5)",
                     2, 3);

}  // namespace cspm
