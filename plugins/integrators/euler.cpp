// Forward Euler in the paper's order (METHOD.md section 6, Table 1): rates at t, update v, rho,
// u, then move with the new velocity (symplectic Euler in x); the run closes the state after.
#include <cspm/integrator.hpp>
#include <cspm/plugin.hpp>

namespace cspm {
namespace {

template <int Dim>
class Euler : public Integrator<Dim> {
 public:
  explicit Euler(const Params&) {}

  int stages() const override { return 1; }
  void stage(int, double dt, const Rates<Dim>& r, Particles<Dim>& ps, Index b, Index e) override {
    const Index l = e - b;
    ps.v.middleCols(b, l) += dt * r.dv.middleCols(b, l);
    ps.rho.segment(b, l) += dt * r.drho.segment(b, l);
    ps.u.segment(b, l) += dt * r.du.segment(b, l);
    ps.x.middleCols(b, l) += dt * ps.v.middleCols(b, l);
  }
};

}  // namespace

CSPM_REGISTER_PLUGIN(Integrator, Euler, "euler",
                     "Forward Euler, the paper's order: v, rho, u first, then x with the new v", 1,
                     2, 3);

}  // namespace cspm
