// Equation of state "ideal_gas": p = (gamma - 1) rho u (METHOD.md Eq. 5) and
// c = sqrt(gamma p / rho) (Eq. 30); u = p / ((gamma - 1) rho) is its inverse.
#include <cmath>
#include <cspm/eos.hpp>
#include <cspm/plugin.hpp>

namespace {

template <int Dim>
class IdealGas : public cspm::EquationOfState<Dim> {
 public:
  static cspm::ParamList params() {
    cspm::ParamList params;
    // positive() makes the bound exclusive, min(1) moves it to 1: gamma > 1.
    params.real("gamma", 1.4, "ratio of specific heats c_p/c_v").positive().min(1.0);
    return params;
  }
  explicit IdealGas(const cspm::Params& p) : gamma_(p.real("gamma")), gm1_(gamma_ - 1.0) {}

  double pressure(double rho, double u) const override { return gm1_ * rho * u; }
  // sqrt(gamma p / rho) with p = (gamma - 1) rho u, written without the division.
  double sound_speed(double /*rho*/, double u) const override {
    return std::sqrt(gamma_ * gm1_ * u);
  }
  double internal_energy(double rho, double p) const override { return p / (gm1_ * rho); }
  std::optional<double> ideal_gamma() const override { return gamma_; }

  void update(cspm::Particles<Dim>& ps, cspm::Index begin, cspm::Index end) const override {
    const double* rho = ps.rho.data();
    const double* u = ps.u.data();
    double* p = ps.p.data();
    double* c = ps.c.data();
    const double gm1 = gm1_, gg = gamma_ * gm1_;  // locals: a store to p could alias a member
    for (cspm::Index i = begin; i < end; ++i) {
      p[i] = gm1 * rho[i] * u[i];
      c[i] = std::sqrt(gg * u[i]);
    }
  }

 private:
  double gamma_;
  double gm1_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(EquationOfState, IdealGas, "ideal_gas",
                     "Ideal gas p = (gamma-1) rho u, c = sqrt(gamma p/rho)", 1, 2, 3);
