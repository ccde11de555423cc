// Modified conservation equations at a wall (METHOD.md section 3a, Eq. 10-11 in 1D, 17-19 in
// general): at a boundary particle the normal-normal velocity gradient, which enters div v in
// Eq. 1 and 3, is replaced by its one-sided value through the wall, ((v_i - v_B) . n) / dn_i.
#include <cspm/boundary.hpp>
#include <cspm/plugin.hpp>
#include <cspm/wall_contact.hpp>

#include "zero_normal.hpp"

namespace cspm {
namespace {

// n points into the gas, so (v_i - v_B) . n / d_i is the difference quotient from the wall to
// the particle; METHOD.md writes (v_B - v_i) . n / dn_i with n pointing out of the gas. By
// default d_i is the particle's distance to the wall: with the paper's dn_i = V_i^(1/D) a particle
// half a spacing from the wall compresses too slowly and goes through it (measured: crosses the
// fixed wall of the 1D tube at t = 0.406 s); `length = spacing` keeps the literal form.
template <int Dim>
class ModifiedEquations : public BoundaryTreatment<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.boolean("zero_normal_velocity", false,
              "Also impose zero normal relative velocity after each step (the paper's stable "
              "combination (a)+(b))");
    p.real("reach", 1.0, "Boundary particles: closer to the wall than reach x local spacing dn_i")
        .positive();
    p.string(
         "length", "distance",
         "Length of the one-sided difference: distance (from the particle to the wall, at least "
         "0.05 dn_i) or spacing (dn_i = V_i^(1/D), the paper's literal Eq. 10-11, 17-19)")
        .choices({"distance", "spacing"});
    return p;
  }
  explicit ModifiedEquations(const Params& p)
      : zero_normal_(p.boolean("zero_normal_velocity")),
        reach_(p.real("reach")),
        by_distance_(p.string("length") == "distance") {}

  void modify_gradients(const Particles<Dim>& ps, const Neighbours<Dim>&, Rates<Dim>& out,
                        const StepContext<Dim>& ctx) override {
    find_wall_contacts(ps, *ctx.walls, ctx.t, reach_, contacts_);
    for (const auto& c : contacts_) {
      // Only where the wall lies between the particle and its mirror image: just past a finite
      // wall's end the particle is in open gas, a hair from the wall's plane, and the one-sided
      // difference over that distance compressed it to p = 4.56, 4.6 times the disk's pressure
      // (the explosion's finite wall).
      if (!(*ctx.walls)[std::size_t(c.wall)].covers(ps.x.col(c.particle), ctx.t)) continue;
      Mat<Dim>& g = out.grad_v[std::size_t(c.particle)];
      const double old_nn = c.normal.dot(g * c.normal);
      const double length = by_distance_ ? std::max(c.distance, 0.05 * c.dn) : c.dn;
      const double new_nn = (ps.v.col(c.particle) - c.wall_velocity).dot(c.normal) / length;
      g += (new_nn - old_nn) * c.normal * c.normal.transpose();
      modified_ += 1;
    }
  }

  /// (b) as a guard against leaks: only particles that approach the wall and would reach it
  /// within the next step (distance < |(v - v_B) . n| dt) lose their normal relative velocity;
  /// pinning every boundary particle would freeze its density (its one-sided div v = 0).
  void after_step(Particles<Dim>& ps, const StepContext<Dim>& ctx) override {
    if (!zero_normal_) return;
    find_wall_contacts(ps, *ctx.walls, ctx.t + ctx.dt, reach_, contacts_);
    std::erase_if(contacts_, [&](const WallContact<Dim>& c) {
      const double vn = (ps.v.col(c.particle) - c.wall_velocity).dot(c.normal);
      return !(vn < 0 && c.distance < -vn * ctx.dt);
    });
    impose_zero_normal_velocity(ps, contacts_, stats_, false);
  }

  void state(StateArchive& a) override {
    a.value("gradients_replaced", modified_);
    a.value("corrected", stats_.corrected);
    a.value("put_back", stats_.put_back);
  }
  std::map<std::string, double> statistics() const override {
    auto s = stats_.as_map("modified_equations");
    s["modified_equations_gradients_replaced"] = modified_;
    return s;
  }

 private:
  bool zero_normal_;
  double reach_;
  bool by_distance_;
  double modified_ = 0;
  ZeroNormalStats stats_;
  std::vector<WallContact<Dim>> contacts_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(BoundaryTreatment, ModifiedEquations, "modified_equations",
                     "Wall-normal velocity gradient replaced by its one-sided value through the "
                     "wall (Eq. 10-11, 17-19)",
                     1, 2, 3);

}  // namespace cspm
