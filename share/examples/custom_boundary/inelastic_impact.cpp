// Example out-of-tree plugin: boundary/inelastic_impact, a partly elastic wall impact.
// The model of a cspm plugin: one class template on the dimension, its parameters, one line
// that registers it.
#include <cspm/boundary.hpp>      // BoundaryTreatment<Dim>: the interface this plugin implements
#include <cspm/plugin.hpp>        // CSPM_REGISTER_PLUGIN, ParamList
#include <cspm/wall_contact.hpp>  // find_wall_contacts: the particles next to each wall
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

// The plugin: after each step, a particle within `reach` x its local spacing of a wall and
// approaching it (relative to the wall) bounces with restitution e:
//   v2 = v1 - (1 + e) ((v1 - v_B) . n) n,
// so the normal relative velocity becomes -e times the one before (e = 1: elastic_impact, e = 0:
// zero normal velocity), and a position that crossed the wall within the step is mirrored back.
// The core constructs one instance per run from the validated deck section [boundary.NAME].
template <int Dim>
class InelasticImpact : public cspm::BoundaryTreatment<Dim> {
 public:
  // The parameters it accepts (typed, with defaults, ranges and docs): the deck is checked
  // against them, and `cspm plugins inelastic_impact` shows them.
  static cspm::ParamList params() {
    cspm::ParamList p;
    p.real("restitution", 0.9,
           "Coefficient of restitution e: the normal velocity relative to the wall after impact "
           "is -e times the one before (1: elastic_impact)")
        .min(0)
        .max(1);
    p.real("reach", 0.5,
           "A particle reaches the wall when closer than reach x local spacing dn_i and "
           "approaching")
        .positive();
    return p;
  }

  explicit InelasticImpact(const cspm::Params& p)
      : restitution_(p.real("restitution")), reach_(p.real("reach")) {}

  void after_step(cspm::Particles<Dim>& ps, const cspm::StepContext<Dim>& ctx) override {
    // Contacts at the end of the step (walls may move): particle, wall normal, wall velocity.
    cspm::find_wall_contacts(ps, *ctx.walls, ctx.t + ctx.dt, reach_, contacts_);
    for (const auto& c : contacts_) {
      auto v = ps.v.col(c.particle);
      const double vn = (v - c.wall_velocity).dot(c.normal);  // < 0: approaching the wall
      if (c.distance < 0) {  // behind the wall: mirror the position back onto the gas side
        ps.x.col(c.particle) -= 2 * c.distance * c.normal;
        mirrored_ += 1;
      }
      if (vn >= 0) continue;  // moving away from the wall: no impact
      v -= (1 + restitution_) * vn * c.normal;
      ps.flags[c.particle] |= cspm::kFlagBoundary;  // shown as a boundary particle in the output
      impacts_ += 1;
    }
  }

  // Counters written to summary.json under "statistics".
  std::map<std::string, double> statistics() const override {
    return {{"inelastic_impact_impacts", impacts_},
            {"inelastic_impact_positions_mirrored", mirrored_}};
  }

 private:
  double restitution_, reach_;
  double impacts_ = 0, mirrored_ = 0;
  std::vector<cspm::WallContact<Dim>> contacts_;  // reused from step to step
};

}  // namespace

// Registers the plugin: its family, class, name, a one-line description and the dimensions it is
// built for. The library's descriptor, which the loader checks before using it, is added by
// cspm_add_plugin (CMakeLists.txt) from these lines.
CSPM_REGISTER_PLUGIN(BoundaryTreatment, InelasticImpact, "inelastic_impact",
                     "Approaching particles bounce off the (moving) wall with restitution e "
                     "(example plugin)",
                     1, 2, 3);
