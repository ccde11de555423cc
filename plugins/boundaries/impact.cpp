// Impact on a wall (METHOD.md section 3c): a particle reaching the wall bounces with restitution
// e and Coulomb friction mu: (v - v_B) . n -> -e (v - v_B) . n, the tangential relative velocity
// reduced by at most mu (1 + e) |(v - v_B) . n|; a position that crossed the wall is put back
// at e times its depth. e = 1, mu = 0 is the paper's elastic impact, Eq. 21, in the form that
// conserves the relative speed (Eq. 21 carries v_B with coefficient 1, right for a fixed wall).
#include <algorithm>
#include <cspm/boundary.hpp>
#include <cspm/plugin.hpp>
#include <cspm/wall_contact.hpp>
#include <string>

namespace cspm {
namespace {

template <int Dim>
class Impact : public BoundaryTreatment<Dim> {
 public:
  static ParamList params() {
    ParamList p = common();
    p.real("restitution", 1.0,
           "e: the normal velocity relative to the wall after impact is -e times the one before "
           "(1: elastic, 0: the particle stops at the wall)")
        .min(0)
        .max(1);
    p.real("friction", 0.0,
           "mu: the tangential relative velocity loses at most mu x the normal impulse per unit "
           "mass, (1 + e) |(v - v_B) . n| (0: frictionless)")
        .min(0);
    return p;
  }
  explicit Impact(const Params& p) : Impact(p, p.real("restitution"), p.real("friction")) {}

  double contact_reach() const override { return reach_; }
  unsigned after_contact(Particles<Dim>& ps, const WallContact<Dim>& c,
                         const StepContext<Dim>&) override {
    unsigned events = 0;
    auto v = ps.v.col(c.particle);
    const double vn = (v - c.wall_velocity).dot(c.normal);
    if (c.distance < 0) {  // crossed within the step: back onto the gas side
      ps.x.col(c.particle) -= (1 + e_) * c.distance * c.normal;
      events |= kMirrored;
    }
    if (vn >= 0) return events;  // moving away from the wall (relative to it): no impact
    v -= (1 + e_) * vn * c.normal;
    if (mu_ > 0) {
      const Vec<Dim> vt = v - c.wall_velocity - (v - c.wall_velocity).dot(c.normal) * c.normal;
      const double speed = vt.norm();
      if (speed > 0) v -= std::min(1.0, mu_ * (1 + e_) * -vn / speed) * vt;
    }
    ps.flags[c.particle] |= kFlagBoundary;
    return events | kImpact;
  }
  std::vector<std::string> contact_events() const override {
    return {"impacts", "positions_mirrored"};  // bits kImpact, kMirrored
  }

 protected:
  static ParamList common() {
    ParamList p;
    p.real(
         "reach", 0.5,
         "A particle reaches the wall when closer than reach x local spacing dn_i and approaching")
        .positive();
    return p;
  }
  Impact(const Params& p, double e, double mu) : reach_(p.real("reach")), e_(e), mu_(mu) {}

 private:
  static constexpr unsigned kImpact = 1, kMirrored = 2;
  double reach_, e_, mu_;
};

/// The paper's elastic impact under its own name (its decks and studies): impact with e = 1,
/// mu = 0.
template <int Dim>
struct ElasticImpact : Impact<Dim> {
  static ParamList params() { return Impact<Dim>::common(); }
  explicit ElasticImpact(const Params& p) : Impact<Dim>(p, 1.0, 0.0) {}
};

}  // namespace

CSPM_REGISTER_PLUGIN(BoundaryTreatment, Impact, "impact",
                     "Approaching particles bounce off the (moving) wall with restitution e and "
                     "Coulomb friction mu (METHOD.md 3c)",
                     1, 2, 3);
CSPM_REGISTER_PLUGIN(
    BoundaryTreatment, ElasticImpact, "elastic_impact",
    "Approaching particles bounce elastically off the (moving) wall (METHOD.md 3c): impact with "
    "e = 1, mu = 0",
    1, 2, 3);

}  // namespace cspm
