// Strong-stability-preserving Runge-Kutta schemes in Shu-Osher form for x, v, rho, u:
// stage k: y <- a_k y0 + (1 - a_k) (y + dt f(y)); SSP-RK2 (Heun) a = {0, 1/2}, SSP-RK3 {0, 3/4,
// 1/3}.
#include <cspm/integrator.hpp>
#include <cspm/plugin.hpp>
#include <vector>

namespace cspm {
namespace {

template <int Dim>
class SspRk : public Integrator<Dim> {
 public:
  SspRk(std::vector<double> a) : a_(std::move(a)) {}

  void step(Particles<Dim>& ps, double dt, System<Dim>& system) override {
    const Index n = ps.n_owned;
    x0_ = ps.x.leftCols(n);
    v0_ = ps.v.leftCols(n);
    rho0_ = ps.rho.head(n);
    u0_ = ps.u.head(n);
    for (double a : a_) {
      system.rates(ps, rates_);
      const double b = 1 - a;
      // x first: dx/dt is the stage velocity.
      ps.x.leftCols(n) = a * x0_ + b * (ps.x.leftCols(n) + dt * ps.v.leftCols(n));
      ps.v.leftCols(n) = a * v0_ + b * (ps.v.leftCols(n) + dt * rates_.dv.leftCols(n));
      ps.rho.head(n) = a * rho0_ + b * (ps.rho.head(n) + dt * rates_.drho.head(n));
      ps.u.head(n) = a * u0_ + b * (ps.u.head(n) + dt * rates_.du.head(n));
      system.close(ps);
    }
  }
  int stages() const override { return int(a_.size()); }

 private:
  std::vector<double> a_;
  Rates<Dim> rates_;
  Points<Dim> x0_, v0_;
  Scalars rho0_, u0_;
};

template <int Dim>
struct SspRk2 : SspRk<Dim> {
  explicit SspRk2(const Params&) : SspRk<Dim>({0.0, 0.5}) {}
};

template <int Dim>
struct SspRk3 : SspRk<Dim> {
  explicit SspRk3(const Params&) : SspRk<Dim>({0.0, 0.75, 1.0 / 3.0}) {}
};

}  // namespace

void register_ssp_rk(Registry& r) {
  register_plugin<Integrator, SspRk2, 1, 2, 3>(
      r, "ssp_rk2", "Second-order SSP Runge-Kutta (Heun), two rate evaluations per step", {});
  register_plugin<Integrator, SspRk3, 1, 2, 3>(
      r, "ssp_rk3",
      "Third-order SSP Runge-Kutta (Shu-Osher), three rate evaluations; stable for central "
      "derivatives up to CFL ~ sqrt(3)",
      {});
}

}  // namespace cspm
