// Forward Euler in the paper's order (METHOD.md section 6, Table 1): rates at t, update v, rho,
// u, close with the EOS and h, then move with the new velocity (symplectic Euler in x).
#include <cspm/execution.hpp>
#include <cspm/integrator.hpp>
#include <cspm/plugin.hpp>

namespace cspm {
namespace {

template <int Dim>
class Euler : public Integrator<Dim> {
 public:
  explicit Euler(const Params&) {}

  void step(Particles<Dim>& ps, double dt, System<Dim>& system) override {
    system.rates(ps, rates_);
    for_each_range(ps.n_owned, [&](Index b, Index e) {
      const Index l = e - b;
      ps.v.middleCols(b, l) += dt * rates_.dv.middleCols(b, l);
      ps.rho.segment(b, l) += dt * rates_.drho.segment(b, l);
      ps.u.segment(b, l) += dt * rates_.du.segment(b, l);
      system.close(ps, b, e);
      ps.x.middleCols(b, l) += dt * ps.v.middleCols(b, l);
    });
  }
  int stages() const override { return 1; }

 private:
  Rates<Dim> rates_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Integrator, Euler, "euler",
                     "Forward Euler, the paper's order: v, rho, u first, then x with the new v", 1,
                     2, 3);

}  // namespace cspm
