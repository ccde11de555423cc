// Forward Euler in the paper's order (METHOD.md section 6, Table 1): rates at t, update v, rho,
// u, close with the EOS and h, then move with the new velocity (symplectic Euler in x).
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
    const Index n = ps.n_owned;
    ps.v.leftCols(n) += dt * rates_.dv.leftCols(n);
    ps.rho.head(n) += dt * rates_.drho.head(n);
    ps.u.head(n) += dt * rates_.du.head(n);
    system.close(ps);
    ps.x.leftCols(n) += dt * ps.v.leftCols(n);
  }
  int stages() const override { return 1; }

 private:
  Rates<Dim> rates_;
};

}  // namespace

void register_euler(Registry& r) {
  register_plugin<Integrator, Euler, 1, 2, 3>(
      r, "euler", "Forward Euler, the paper's order: v, rho, u first, then x with the new v", {});
}

}  // namespace cspm
