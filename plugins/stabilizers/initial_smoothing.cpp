// Initial smoothing (Monaghan 1997; METHOD.md section 5, Eq. 32, and 8.8, Eq. I1-I2) of rho and u
// across the scene's initial discontinuity: f = (f_in + f_out e^(x/d)) / (1 + e^(x/d)), once.
#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>
#include <string>
#include <vector>

namespace cspm {
namespace {

/// Beyond |x/d| = kMaxExponent the blend equals the side state to e^-50 ~ 2e-22 relative:
/// such particles keep the scene's values (and the exponential never overflows).
constexpr double kMaxExponent = 50.0;

/// Each owned particle takes the discontinuity nearest to it (smallest |distance|); x is the
/// signed distance (< 0 inside), d = width x half the larger adjacent particle spacing (Eq. 32)
/// or, with spacing = own, half the spacing of the particle's own side (Eq. I1: the same number
/// of particles smoothed on each side). With isentropic = true the blend is of p, and each
/// particle keeps its side's entropy (Eq. I2): the entropy a particle carries stays with it to
/// the contact, where a blended one is a density error for the rest of the run. Masses and
/// velocities are unchanged; p and c follow from the EOS (the core closes the state afterwards).
template <int Dim>
class InitialSmoothing : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("width", 1.0,
           "d in units of half the particle spacing that spacing names (by default the larger "
           "adjacent one)")
        .positive();
    p.string("spacing", "larger",
             "Which spacing d is measured in: larger (the larger of the two sides', Eq. 32) or "
             "own (each side's own: as many particles smoothed on either side, Eq. I1)")
        .choices({"larger", "own"});
    p.boolean("isentropic", false,
              "Blend p and keep each particle on its own side's isentrope, rho = rho_near "
              "(p/p_near)^(1/gamma) (Eq. I2, gamma = rho c^2/p: an ideal gas); false: blend rho "
              "and u (Eq. 32)");
    return p;
  }
  explicit InitialSmoothing(const Params& p)
      : width_(p.real("width")),
        own_(p.string("spacing") == "own"),
        isentropic_(p.boolean("isentropic")) {}

  void initialize(Particles<Dim>& ps, const StepContext<Dim>& ctx) override {
    if (!ctx.discontinuities || ctx.discontinuities->empty())
      throw InputError("initial_smoothing: the scene poses no initial discontinuity");
    const std::vector<Discontinuity<Dim>>& ds = *ctx.discontinuities;
    std::vector<double> d_in(ds.size()), d_out(ds.size());
    for (std::size_t k = 0; k < ds.size(); ++k) {
      if (!ds[k].distance)
        throw InputError("initial_smoothing: initial discontinuity " + std::to_string(k) +
                         " has no distance function");
      const double larger = std::max(ds[k].spacing_in, ds[k].spacing_out);
      d_in[k] = width_ * 0.5 * (own_ ? ds[k].spacing_in : larger);
      d_out[k] = width_ * 0.5 * (own_ ? ds[k].spacing_out : larger);
      if (!(std::min(d_in[k], d_out[k]) > 0) || !std::isfinite(std::max(d_in[k], d_out[k])))
        throw InputError("initial_smoothing: initial discontinuity " + std::to_string(k) +
                         " has no particle spacing (spacing_in, spacing_out must be > 0)");
    }
    changed_ = 0;
    for (Index i = 0; i < ps.n_owned; ++i) {
      const Vec<Dim> xi = ps.x.col(i);
      std::size_t best = 0;
      double x = ds[0].distance(xi);
      for (std::size_t k = 1; k < ds.size(); ++k) {
        const double xk = ds[k].distance(xi);
        if (std::abs(xk) < std::abs(x)) best = k, x = xk;
      }
      if (!std::isfinite(x))
        throw InputError("initial_smoothing: the distance of particle " + std::to_string(i) +
                         " from the initial discontinuity is not finite");
      const double s = std::abs(x / (x < 0 ? d_in[best] : d_out[best]));
      if (s >= kMaxExponent) continue;
      // Eq. 32 as f_near + (f_far - f_near) / (1 + e^|x/d|): the same function, but it tends to
      // the near side's state exactly (no round-off step at the edge of the band) and is
      // monotone on either side in floating point too.
      const Discontinuity<Dim>& dc = ds[best];
      const bool inside = x < 0;
      const double weight = 1.0 / (1.0 + std::exp(s));
      const double rho_near = inside ? dc.rho_in : dc.rho_out,
                   rho_far = inside ? dc.rho_out : dc.rho_in;
      const double u_near = inside ? dc.u_in : dc.u_out, u_far = inside ? dc.u_out : dc.u_in;
      if (isentropic_) {
        // The particle's gamma (the core closed p and c from the scene's state): p_K =
        // (gamma - 1) rho_K u_K on either side; along the near side's isentrope rho ~ p^(1/gamma)
        // and u ~ p^((gamma - 1)/gamma).
        const double g = ps.rho[i] * ps.c[i] * ps.c[i] / ps.p[i];
        if (!(g > 1) || !std::isfinite(g))
          throw InputError(
              "initial_smoothing: isentropic = true needs an ideal gas with p > 0 (rho "
              "c^2 / p = " +
              std::to_string(g) + " at particle " + std::to_string(i) +
              "); use isentropic = false");
        const double ratio = 1 + (rho_far * u_far / (rho_near * u_near) - 1) * weight;  // p/p_near
        ps.rho[i] = rho_near * std::pow(ratio, 1 / g);
        ps.u[i] = u_near * std::pow(ratio, (g - 1) / g);
      } else {
        ps.rho[i] = rho_near + (rho_far - rho_near) * weight;
        ps.u[i] = u_near + (u_far - u_near) * weight;
      }
      ++changed_;
    }
  }

  void state(StateArchive& a) override { a.value("changed", changed_); }
  std::map<std::string, double> statistics() const override {
    return {{"initial_smoothing_particles", double(changed_)}};
  }

 private:
  double width_;
  bool own_, isentropic_;
  long changed_ = 0;  // particles within 50 d of a discontinuity
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Stabilizer, InitialSmoothing, "initial_smoothing",
    "Initial smoothing of rho and u across the initial discontinuity (Monaghan 1997, Eq. 32)", 1, 2,
    3);

}  // namespace cspm
