// Elastic impact on a wall (METHOD.md section 3c): a particle reaching the wall bounces as a
// frictionless impactor on a heavy wall, v2 = v1 - 2 ((v1 - v_B) . n) n, and a position that
// crossed the wall is mirrored back. The paper's Eq. 21 carries v_B with coefficient 1, not 2:
// that is right only for a fixed wall; this is the form that conserves the relative speed.
#include <cspm/boundary.hpp>
#include <cspm/plugin.hpp>
#include <cspm/wall_contact.hpp>

namespace cspm {
namespace {

template <int Dim>
class ElasticImpact : public BoundaryTreatment<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real(
         "reach", 0.5,
         "A particle reaches the wall when closer than reach x local spacing dn_i and approaching")
        .positive();
    return p;
  }
  explicit ElasticImpact(const Params& p) : reach_(p.real("reach")) {}

  void after_step(Particles<Dim>& ps, const StepContext<Dim>& ctx) override {
    find_wall_contacts(ps, *ctx.walls, ctx.t + ctx.dt, reach_, contacts_);
    for (const auto& c : contacts_) {
      auto v = ps.v.col(c.particle);
      const double vn = (v - c.wall_velocity).dot(c.normal);
      if (c.distance < 0) {  // crossed within the step: mirror the position
        ps.x.col(c.particle) -= 2 * c.distance * c.normal;
        mirrored_ += 1;
      }
      if (vn >= 0) continue;  // moving away from the wall (relative to it): no impact
      v -= 2 * vn * c.normal;
      ps.flags[c.particle] |= kFlagBoundary;
      impacts_ += 1;
    }
  }

  std::map<std::string, double> statistics() const override {
    return {{"elastic_impact_impacts", impacts_}, {"elastic_impact_positions_mirrored", mirrored_}};
  }

 private:
  double reach_;
  double impacts_ = 0, mirrored_ = 0;
  std::vector<WallContact<Dim>> contacts_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    BoundaryTreatment, ElasticImpact, "elastic_impact",
    "Approaching particles bounce elastically off the (moving) wall (METHOD.md 3c)", 1, 2, 3);

}  // namespace cspm
