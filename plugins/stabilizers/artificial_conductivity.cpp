// Artificial thermal conductivity (METHOD.md section 8.1, Eq. C1-C3; Price 2008): a pairwise heat
// exchange du_i/dt += sum_j m_j alpha_u v_sig^u (u_i - u_j) F_ij / rhobar_ij, F_ij = dW/dr <= 0.
#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>

namespace cspm {
namespace {

/// Price's conductivity term, in the thermal-energy equation only (no momentum): each pair moves
/// energy from the hotter particle to the colder one, m_i du_i = -m_j du_j for the pair's term,
/// so sum_i m_i du_i/dt = 0 on any state. F_ij = x_ij / |x_ij| . grad_i W_ij = dW/dr(r_ij, h_ij),
/// the plain kernel gradient with the pair's symmetric h_ij (not a corrected gradient, which is
/// not antisymmetric and would break that balance). The signal speed:
///   pressure: v_sig^u = sqrt(|p_i - p_j| / rhobar_ij) (Price 2008): zero where the
///             pressure is uniform, so a contact in pressure balance is not spread further, and
///             its startup blip (u jumps, p must not) is what drives it;
///   velocity: v_sig^u = |v_ij . x_ij| / |x_ij| (Price et al. 2018 after Wadsley et al. 2008; for
///             flows with gravity, where a hydrostatic pressure gradient must not conduct).
template <int Dim>
class ArtificialConductivity : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("alpha_u", 1.0, "Conductivity coefficient alpha_u (Price 2008: 1)").min(0);
    p.string("signal", "pressure",
             "Signal speed v_sig^u: pressure, sqrt(|p_i - p_j| / rhobar) (Price 2008); velocity, "
             "|v_ij . x_ij| / |x_ij| (Wadsley et al. 2008, for flows with gravity)")
        .choices({"pressure", "velocity"});
    return p;
  }
  explicit ArtificialConductivity(const Params& p)
      : alpha_u_(p.real("alpha_u")), velocity_signal_(p.string("signal") == "velocity") {}

  void add_rates(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                 const StepContext<Dim>&) override {
    const Index n = ps.n_owned;
    for_each_particle(n, [&](Index i) {
      double du = 0;
      const double ui = ps.u[i];
      // Per pair v_sig F_ij / rhobar with one square root and one division: F_ij = r dW/dr / r
      // (dwdr_r), so v_sig F_ij = |v_ij . x_ij| dwdr_r (velocity) or
      // sqrt(|p_i - p_j| r^2 / rhobar) dwdr_r (pressure). No test of u_i = u_j: its term is an
      // exact 0 anyway, and the loop keeps no branch.
      for (const auto pair : nb.row(i)) {
        const Index j = pair.j();
        const double uij = ui - ps.u[j];
        const double inv_rhobar = 2 / (ps.rho[i] + ps.rho[j]);
        const Vec<Dim> dx = pair.dx();
        const double vsig_r =
            velocity_signal_
                ? std::abs((ps.v.col(i) - ps.v.col(j)).dot(dx))
                : std::sqrt(std::abs(ps.p[i] - ps.p[j]) * dx.squaredNorm() * inv_rhobar);
        // (u_i - u_j) F_ij <= 0 for u_i > u_j (dwdr_r <= 0): the hotter particle cools
        du += ps.m[j] * vsig_r * pair.dwdr_r() * uij * inv_rhobar;
      }
      du *= alpha_u_;
      out.du[i] += du;
    });
  }

 private:
  double alpha_u_;
  bool velocity_signal_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Stabilizer, ArtificialConductivity, "artificial_conductivity",
                     "Artificial thermal conductivity: pairwise heat exchange (Price 2008)", 1, 2,
                     3);

}  // namespace cspm
