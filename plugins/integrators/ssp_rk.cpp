// Strong-stability-preserving Runge-Kutta schemes in Shu-Osher form for x, v, rho, u:
// stage k: y <- a_k y0 + (1 - a_k) (y + dt f(y)); SSP-RK2 (Heun) a = {0, 1/2}, SSP-RK3 {0, 3/4,
// 1/3}.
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

  int stages() const override { return int(a_.size()); }
  void begin_step(const Particles<Dim>& ps, double) override {
    const Index n = ps.n_owned;
    x0_.resize(Dim, n);
    v0_.resize(Dim, n);
    rho0_.resize(n);
    u0_.resize(n);
    for_each_range(n, [&](Index b, Index e) {
      x0_.middleCols(b, e - b) = ps.x.middleCols(b, e - b);
      v0_.middleCols(b, e - b) = ps.v.middleCols(b, e - b);
      rho0_.segment(b, e - b) = ps.rho.segment(b, e - b);
      u0_.segment(b, e - b) = ps.u.segment(b, e - b);
    });
  }
  void stage(int k, double dt, const Rates<Dim>& r, Particles<Dim>& ps, Index b, Index e) override {
    const double a = a_[std::size_t(k)], c = 1 - a;
    const Index l = e - b;
    auto x = ps.x.middleCols(b, l), v = ps.v.middleCols(b, l);
    auto rho = ps.rho.segment(b, l), u = ps.u.segment(b, l);
    // x first: dx/dt is the stage velocity.
    x = a * x0_.middleCols(b, l) + c * (x + dt * v);
    v = a * v0_.middleCols(b, l) + c * (v + dt * r.dv.middleCols(b, l));
    rho = a * rho0_.segment(b, l) + c * (rho + dt * r.drho.segment(b, l));
    u = a * u0_.segment(b, l) + c * (u + dt * r.du.segment(b, l));
  }

 private:
  std::vector<double> a_;
  Points<Dim> x0_, v0_;  // the state at the start of the step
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
