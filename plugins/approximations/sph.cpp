// Standard SPH gradients: symmetric pressure gradient (momentum conserving) and the difference
// form of the velocity gradient, so Eq. 1-3 become the classical SPH equations of the paper.
#include <cspm/approximation.hpp>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>

namespace cspm {
namespace {

template <int Dim>
class Sph : public Approximation<Dim> {
 public:
  explicit Sph(const Params&) {}

  void gradients(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out) override {
    const Index n = ps.n_owned;
    for_each_particle(n, [&](Index i) {
      const double pi_rho2 = ps.p[i] / (ps.rho[i] * ps.rho[i]);
      Vec<Dim> gp = Vec<Dim>::Zero();
      Mat<Dim> gv = Mat<Dim>::Zero();
      for (const auto pair : nb.row(i)) {
        const Index j = pair.j();
        const Vec<Dim> g = pair.gradw();
        gp += ps.m[j] * (pi_rho2 + ps.p[j] / (ps.rho[j] * ps.rho[j])) * g;
        gv += ps.m[j] * g * (ps.v.col(j) - ps.v.col(i)).transpose();
      }
      out.grad_p.col(i) = ps.rho[i] * gp;
      out.grad_v[std::size_t(i)] = gv / ps.rho[i];
    });
  }
};

}  // namespace

CSPM_REGISTER_PLUGIN(Approximation, Sph, "sph",
                     "Standard SPH: symmetric pressure gradient, difference-form velocity gradient",
                     1, 2, 3);

}  // namespace cspm
