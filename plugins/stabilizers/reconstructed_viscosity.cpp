// Monaghan-Gingold viscosity on a limited linear reconstruction of the velocity jump to the pair
// midpoint (METHOD.md section 8.2, Eq. R1-R4; Frontiere, Raskin & Owen 2017; Rosswog 2020).
#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>
#include <vector>

#include "monaghan_pair.hpp"
#include "viscosity_switch.hpp"

namespace cspm {
namespace {

/// Eq. 28-29 with v_ij . x_ij replaced by the jump of the velocities reconstructed from each side
/// to the midpoint with the gradients the approximation computed this stage (out.grad_v):
///   v_i* = v_i - phi_ij/2 (grad v_i)^T x_ij,  v_j* = v_j + phi_ij/2 (grad v_j)^T x_ij,
/// so only the projections q_i = x_ij . grad v_i . x_ij enter, and v_ij* . x_ij =
/// v_ij . x_ij - L(q_i, q_j) with L the limited slope: the harmonic mean 2 q_i q_j / (q_i + q_j)
/// (van Leer) or the smaller of the two (minmod) when they have the same sign, else 0.
/// A linear velocity field gives q_i = q_j = v_ij . x_ij: no viscosity (pure compression is not a
/// shock); at a shock the projections differ in size and L falls back towards 0 (full viscosity).
template <int Dim>
class ReconstructedViscosity : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("alpha", 1.0, "Linear coefficient alpha of Eq. 28 (with a switch: its maximum)").min(0);
    p.real("beta", 1.0, "Quadratic coefficient beta of Eq. 28").min(0);
    p.real("eta2", 0.01, "eta^2 of Eq. 29, keeps phi finite for close particles").positive();
    p.string("limiter", "van_leer",
             "Slope limiter of the reconstruction: van_leer (harmonic mean of the two projected "
             "slopes) or minmod (the smaller one); both 0 where the slopes differ in sign")
        .choices({"van_leer", "minmod"});
    p.real("eta_crit", 1.0,
           "Pairs closer than eta_crit local spacings get the reconstruction faded out, "
           "exp(-((eta - eta_crit) / eta_fold)^2), full viscosity as they close in (0: never)")
        .min(0);
    p.real("eta_fold", 0.2, "Width of that fade, in local spacings").positive();
    ViscositySwitch::declare(p);
    return p;
  }
  explicit ReconstructedViscosity(const Params& p)
      : alpha_(p.real("alpha")),
        beta_(p.real("beta")),
        eta2_(p.real("eta2")),
        minmod_(p.string("limiter") == "minmod"),
        eta_crit_(p.real("eta_crit")),
        eta_fold_(p.real("eta_fold")),
        switch_(p, "reconstructed_viscosity_alpha") {}

  void initialize(Particles<Dim>& ps, const StepContext<Dim>&) override { switch_.initialize(ps); }

  void add_rates(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                 const StepContext<Dim>&) override {
    if (eta_crit_ > 0) {  // the local spacings V^(1/D) of every point, ghosts included
      spacing_.resize(std::size_t(ps.size()));
      for_each_particle(ps.size(), [&](Index j) {
        const double vol = ps.volume(j);
        spacing_[std::size_t(j)] = Dim == 1 ? vol : Dim == 2 ? std::sqrt(vol) : std::cbrt(vol);
      });
    }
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
    switch_.statistics("reconstructed_viscosity", s);
    return s;
  }

 private:
  /// The limited slope L(q_i, q_j): symmetric in i, j (so Pi_ij = Pi_ji and momentum is
  /// conserved), 0 for slopes of opposite signs (an extremum between the particles).
  double limited(double qi, double qj) const {
    if (!(qi * qj > 0)) return 0;
    if (minmod_) return std::abs(qi) < std::abs(qj) ? qi : qj;
    return 2 * qi * qj / (qi + qj);
  }

  template <bool Switched>
  void add(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
           const double* alpha) {
    const Index n = ps.n_owned;
    const Mat<Dim>* grad = out.grad_v.data();
    add_monaghan_viscosity<Switched>(
        ps, nb, out, alpha_, beta_, eta2_, alpha,
        [&](Index i, Index j, const Vec<Dim>& dx, double vx) {
          // A ghost (j >= n) has no gradient of its own this stage: its pairs keep the plain
          // jump (L = 0), i.e. the viscosity of Eq. 28 next to the walls.
          if (j >= n) return vx;
          double rec = limited(dx.dot(grad[i] * dx), dx.dot(grad[j] * dx));
          if (eta_crit_ > 0 && rec != 0) {  // compared squared: the root for close pairs only
            const double dn = std::max(spacing_[std::size_t(i)], spacing_[std::size_t(j)]);
            const double r2 = dx.squaredNorm();
            if (r2 < eta_crit_ * eta_crit_ * dn * dn) {
              const double f = (std::sqrt(r2) / dn - eta_crit_) / eta_fold_;
              rec *= std::exp(-f * f);
            }
          }
          return vx - rec;  // v_ij* . x_ij
        });
  }

  double alpha_, beta_, eta2_;
  bool minmod_;
  double eta_crit_, eta_fold_;
  ViscositySwitch switch_;
  std::vector<double> spacing_;  // V_j^(1/D) of every point, when eta_crit > 0
};

}  // namespace

CSPM_REGISTER_PLUGIN(Stabilizer, ReconstructedViscosity, "reconstructed_viscosity",
                     "Monaghan-Gingold viscosity on the limited linear reconstruction of the "
                     "velocity jump to the pair midpoint (Frontiere et al. 2017)",
                     1, 2, 3);

}  // namespace cspm
