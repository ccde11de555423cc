// Monaghan-Gingold artificial viscosity (METHOD.md section 5, Eq. 28-29): Pi_ij for approaching
// pairs, added to Dv/Dt as -sum m_j Pi_ij grad W and to Du/Dt as 1/2 sum m_j Pi_ij v_ij.grad W.
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>

#include "monaghan_pair.hpp"
#include "viscosity_switch.hpp"

namespace cspm {
namespace {

template <int Dim>
class ArtificialViscosity : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("alpha", 1.0,
           "Linear (bulk) viscosity coefficient alpha of Eq. 28 (with a switch: its maximum)")
        .min(0);
    p.real("beta", 1.0, "Quadratic (von Neumann-Richtmyer) coefficient beta of Eq. 28").min(0);
    p.real("eta2", 0.01, "eta^2 of Eq. 29, keeps phi finite for close particles").positive();
    ViscositySwitch::declare(p);
    return p;
  }
  explicit ArtificialViscosity(const Params& p)
      : alpha_(p.real("alpha")),
        beta_(p.real("beta")),
        eta2_(p.real("eta2")),
        switch_(p, "artificial_viscosity_alpha") {}

  void initialize(Particles<Dim>& ps, const StepContext<Dim>&) override { switch_.initialize(ps); }

  void add_rates(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                 const StepContext<Dim>&) override {
    if (!switch_.on()) return add<false>(ps, nb, out, nullptr);
    switch_.record(out, ps.n_owned);
    add<true>(ps, nb, out, switch_.alpha(ps));
  }

  void after_step(Particles<Dim>& ps, const Neighbours<Dim>&,
                  const StepContext<Dim>& ctx) override {
    if (switch_.on()) switch_.advance(ps, ctx.dt);
  }

  void state(StateArchive& a) override { switch_.state(a); }
  std::map<std::string, double> statistics() const override {
    std::map<std::string, double> s;
    switch_.statistics("artificial_viscosity", s);
    return s;
  }

 private:
  template <bool Switched>
  void add(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
           const double* alpha) {
    add_monaghan_viscosity<Switched>(ps, nb, out, alpha_, beta_, eta2_, alpha,
                                     [](Index, Index, const Vec<Dim>&, double vx) { return vx; });
  }

  double alpha_, beta_, eta2_;
  ViscositySwitch switch_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Stabilizer, ArtificialViscosity, "artificial_viscosity",
                     "Monaghan-Gingold artificial viscosity (Eq. 28-29)", 1, 2, 3);

}  // namespace cspm
