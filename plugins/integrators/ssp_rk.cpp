// Strong-stability-preserving Runge-Kutta schemes in Shu-Osher form for x, v, rho, u:
// stage k: y <- a_k y0 + (1 - a_k) (y + dt f(y)); SSP-RK2 (Heun) a = {0, 1/2}, SSP-RK3 {0, 3/4,
// 1/3}.
#include <cspm/big_vector.hpp>
#include <cspm/execution.hpp>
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
    resize_big(x0_, Dim, n);
    resize_big(v0_, Dim, n);
    resize_big(rho0_, n, 1);
    resize_big(u0_, n, 1);
    for_each_range(n, [&](Index b, Index e) {
      x0_.middleCols(b, e - b) = ps.x.middleCols(b, e - b);
      v0_.middleCols(b, e - b) = ps.v.middleCols(b, e - b);
      rho0_.segment(b, e - b) = ps.rho.segment(b, e - b);
      u0_.segment(b, e - b) = ps.u.segment(b, e - b);
    });
    for (double a : a_) {
      system.rates(ps, rates_);
      const double c = 1 - a;
      for_each_range(n, [&](Index b, Index e) {
        const Index l = e - b;
        auto x = ps.x.middleCols(b, l), v = ps.v.middleCols(b, l);
        auto rho = ps.rho.segment(b, l), u = ps.u.segment(b, l);
        // x first: dx/dt is the stage velocity.
        x = a * x0_.middleCols(b, l) + c * (x + dt * v);
        v = a * v0_.middleCols(b, l) + c * (v + dt * rates_.dv.middleCols(b, l));
        rho = a * rho0_.segment(b, l) + c * (rho + dt * rates_.drho.segment(b, l));
        u = a * u0_.segment(b, l) + c * (u + dt * rates_.du.segment(b, l));
        system.close(ps, b, e);  // p, c and h of the range while it is in cache
      });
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

CSPM_REGISTER_PLUGIN(Integrator, SspRk2, "ssp_rk2",
                     "Second-order SSP Runge-Kutta (Heun), two rate evaluations per step", 1, 2, 3);
CSPM_REGISTER_PLUGIN(Integrator, SspRk3, "ssp_rk3",
                     "Third-order SSP Runge-Kutta (Shu-Osher), three rate evaluations; stable for "
                     "central derivatives up to CFL ~ sqrt(3)",
                     1, 2, 3);

}  // namespace cspm
