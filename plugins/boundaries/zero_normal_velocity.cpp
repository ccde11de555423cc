// Zero normal relative velocity (METHOD.md section 3b) as a treatment of its own: after each
// step a boundary particle's normal velocity becomes the wall's; tangential velocity is free.
#include <cspm/boundary.hpp>
#include <cspm/plugin.hpp>

#include "zero_normal.hpp"

namespace cspm {
namespace {

template <int Dim>
class ZeroNormalVelocity : public BoundaryTreatment<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("reach", 1.0, "Boundary particles: closer to the wall than reach x local spacing dn_i")
        .positive();
    return p;
  }
  explicit ZeroNormalVelocity(const Params& p) : reach_(p.real("reach")) {}

  void after_step(Particles<Dim>& ps, const StepContext<Dim>& ctx) override {
    stats_ = for_each_wall_contact(ps, *ctx.walls, ctx.t + ctx.dt, reach_, stats_,
                                   [&](const WallContact<Dim>& c, ZeroNormalStats& s) {
                                     impose_zero_normal_velocity(ps, c, s);
                                   });
  }

  std::map<std::string, double> statistics() const override {
    return stats_.as_map("zero_normal_velocity");
  }

 private:
  double reach_;
  ZeroNormalStats stats_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    BoundaryTreatment, ZeroNormalVelocity, "zero_normal_velocity",
    "Normal velocity of boundary particles set to the wall's after each step (METHOD.md 3b)", 1, 2,
    3);

}  // namespace cspm
