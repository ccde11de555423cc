// Zero normal relative velocity (METHOD.md section 3b, Eq. B1) as a treatment of its own: after
// each step a boundary particle's normal velocity becomes the wall's; tangential velocity is free.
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
    p.boolean("heat", false,
              "Add the normal kinetic energy taken away (in the wall's frame) to the particle's "
              "internal energy, so that the wall keeps the gas's energy (METHOD.md Eq. B1); "
              "false: it is lost, as in the paper");
    return p;
  }
  explicit ZeroNormalVelocity(const Params& p)
      : reach_(p.real("reach")), heat_(p.boolean("heat")) {}

  double contact_reach() const override { return reach_; }
  unsigned after_contact(Particles<Dim>& ps, const WallContact<Dim>& c,
                         const StepContext<Dim>&) override {
    ZeroNormalStats s;
    impose_zero_normal_velocity(ps, c, s, heat_);
    return 1u | (s.put_back > 0 ? 2u : 0u);
  }
  std::vector<std::string> contact_events() const override {
    return {"normal_velocity_corrections", "particles_put_back_on_wall"};
  }

 private:
  double reach_;
  bool heat_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    BoundaryTreatment, ZeroNormalVelocity, "zero_normal_velocity",
    "Normal velocity of boundary particles set to the wall's after each step (METHOD.md 3b)", 1, 2,
    3);

}  // namespace cspm
