// Monaghan-Gingold artificial viscosity (METHOD.md section 5, Eq. 28-29): Pi_ij for approaching
// pairs, added to Dv/Dt as -sum m_j Pi_ij grad W and to Du/Dt as 1/2 sum m_j Pi_ij v_ij.grad W.
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>

namespace cspm {
namespace {

template <int Dim>
class ArtificialViscosity : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("alpha", 1.0, "Linear (bulk) viscosity coefficient alpha of Eq. 28").min(0);
    p.real("beta", 1.0, "Quadratic (von Neumann-Richtmyer) coefficient beta of Eq. 28").min(0);
    p.real("eta2", 0.01, "eta^2 of Eq. 29, keeps phi finite for close particles").positive();
    return p;
  }
  explicit ArtificialViscosity(const Params& p)
      : alpha_(p.real("alpha")), beta_(p.real("beta")), eta2_(p.real("eta2")) {}

  void add_rates(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                 const StepContext<Dim>&) override {
    const Index n = ps.n_owned;
    for_each_particle(n, [&](Index i) {
      Vec<Dim> dv = Vec<Dim>::Zero();
      double du = 0;
      for (const auto pair : nb.row(i)) {
        const Index j = pair.j();
        const Vec<Dim> vij = ps.v.col(i) - ps.v.col(j);
        const Vec<Dim> dx = pair.dx();
        const double vx = vij.dot(dx);
        if (vx >= 0) continue;
        const double h = 0.5 * (ps.h[i] + ps.h[j]);
        const double cbar = 0.5 * (ps.c[i] + ps.c[j]), rhobar = 0.5 * (ps.rho[i] + ps.rho[j]);
        // phi = h vx / q, pi_ij = (-alpha cbar phi + beta phi^2) / rhobar, with one division
        // (two dependent ones would make the loop wait on the divider)
        const double q = dx.squaredNorm() + eta2_ * h * h, hv = h * vx;
        const double pi_ij = hv * (beta_ * hv - alpha_ * cbar * q) / (q * q * rhobar);
        const Vec<Dim> g = dx * pair.dwdr_r();
        dv -= ps.m[j] * pi_ij * g;
        du += 0.5 * ps.m[j] * pi_ij * vij.dot(g);
      }
      out.dv.col(i) += dv;
      out.du[i] += du;
    });
  }

 private:
  double alpha_, beta_, eta2_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Stabilizer, ArtificialViscosity, "artificial_viscosity",
                     "Monaghan-Gingold artificial viscosity (Eq. 28-29)", 1, 2, 3);

}  // namespace cspm
