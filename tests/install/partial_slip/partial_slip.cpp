// partial_slip: out-of-tree boundary treatment written from docs/plugin-guide.md. After each step
// it multiplies the wall-relative tangential velocity of particles at a wall by (1 - friction).
#include <cspm/boundary.hpp>
#include <cspm/plugin.hpp>
#include <cspm/wall_contact.hpp>
#include <map>
#include <string>

namespace {
template <int Dim>
class PartialSlip : public cspm::BoundaryTreatment<Dim> {
 public:
  static cspm::ParamList params() {
    cspm::ParamList p;
    p.real("friction", 0.5, "Tangential velocity relative to the wall is scaled by 1 - friction")
        .min(0)
        .max(1);
    p.real("reach", 1.0, "Contact: closer to a wall than reach x local spacing").positive();
    return p;
  }
  explicit PartialSlip(const cspm::Params& p)
      : friction_(p.real("friction")), reach_(p.real("reach")) {}

  void after_step(cspm::Particles<Dim>& ps, const cspm::StepContext<Dim>& ctx) override {
    if (friction_ == 0) return;  // free slip: leave the state (and flags) untouched
    hits_ = cspm::for_each_wall_contact(ps, *ctx.walls, ctx.t + ctx.dt, reach_, hits_,
                                        [&](const cspm::WallContact<Dim>& c, double& hits) {
                                          auto v = ps.v.col(c.particle);
                                          const auto rel = (v - c.wall_velocity).eval();
                                          v -= friction_ * (rel - rel.dot(c.normal) * c.normal);
                                          ps.flags[c.particle] |= cspm::kFlagBoundary;
                                          hits += 1;
                                        });
  }
  std::map<std::string, double> statistics() const override {
    return {{"partial_slip_contacts", hits_}};
  }

 private:
  double friction_, reach_, hits_ = 0;
};
}  // namespace

CSPM_REGISTER_PLUGIN(BoundaryTreatment, PartialSlip, "partial_slip",
                     "Partial slip: damps the wall-relative tangential velocity by 1 - friction", 1,
                     2, 3);
