// Density from the particles' positions (METHOD.md section 8.6, Eq. D1-D3): after every `every`
// steps from step `start` on, rho_i <- k_i S_i, S_i = m_i W(0, h_i) + sum_j m_j W(r_ij, h_ij),
// k_i = rho_i / S_i at the first summation.
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>
#include <stdexcept>
#include <vector>

namespace cspm {
namespace {

constexpr const char* kField = "density_summation_k";  // k_i of Eq. D2

/// Why: the continuity equation drho/dt = -rho div v (Eq. 1) carries a particle through a
/// shock with the kernel-smoothed div v, and the density it arrives at need not be the one its
/// neighbours' spacing gives: behind a strong shock the two differ by a few per cent at every
/// resolution (the 2 m/s piston, docs/validation/pistons.md), and so does p. The kernel sum S_i
/// follows the particles as they lie. Its ratio to the density at the first call, k_i (a field,
/// `density_summation_k`, so that it travels with the particle), takes out what S_i gets wrong
/// of the initial layout: the kernel's quadrature error on a lattice (0.35 % in 1D at h = 1.3
/// spacings) and the deficit at a free surface; so a uniform gas at rest keeps its density. The
/// core then closes the state (p, c and h from the EOS); u is kept, so the internal energy sum
/// m u is unchanged. Needs mirror ghosts at walls ([simulation] mirror_ghosts) where particles
/// move along them. `start` delays the first summation, and so the calibration, past the first
/// steps (Eq. D3): why, see start_help.
template <int Dim>
class DensitySummation : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.integer("every", 1, "Steps between two summations (1: after every step)").min(1);
    p.integer("start", 1, start_help).min(1);
    return p;
  }
  explicit DensitySummation(const Params& p)
      : every_(p.integer("every")), start_(p.integer("start")) {}

  void initialize(Particles<Dim>& ps, const StepContext<Dim>&) override {
    ps.require_field(kField).setConstant(1.0);
  }

  std::optional<NeighbourRequest> step_neighbours() const override {
    return NeighbourRequest{1.0, PairData::values};
  }

  void after_step(Particles<Dim>& ps, const Neighbours<Dim>& nb,
                  const StepContext<Dim>& ctx) override {
    if (++steps_ < start_ || steps_ % every_ != 0) return;
    Scalars& k = ps.require_field(kField);  // made in initialize, normally
    if (!ctx.kernel)
      throw std::invalid_argument("density_summation: the step context has no kernel");
    const Index n = ps.n_owned;
    if (zeros_.size() != n) zeros_.setZero(n);
    w0_.resize(n);
    dw0_.resize(n);
    for_each_range(n, [&](Index b, Index e) {
      ctx.kernel->evaluate(zeros_.data() + b, ps.h.data() + b, w0_.data() + b, dw0_.data() + b,
                           e - b);
    });
    rho_new_.resize(n);
    const auto densities = [&](Index b, Index e) {
      double largest = 0;
      for (Index i = b; i < e; ++i) {
        double sum = ps.m[i] * w0_[i];
        for (const auto pair : nb.row(i)) sum += ps.m[pair.j()] * pair.w();
        if (calls_ == 0) k[i] = ps.rho[i] / sum;  // the first call calibrates (Eq. D2)
        rho_new_[i] = k[i] * sum;
        largest = std::max(largest, std::abs(rho_new_[i] / ps.rho[i] - 1));
      }
      return largest;
    };
    const double change =
        reduce(n, 0.0, densities, [](double a, double b) { return std::max(a, b); });
    ps.rho.head(n) = rho_new_;
    calls_ += 1;
    max_change_ = std::max(max_change_, change);
  }

  void state(StateArchive& a) override {
    a.value("steps", steps_);
    a.value("calls", calls_);
    a.value("max_change", max_change_);
  }

  std::map<std::string, double> statistics() const override {
    return {{"density_summation_calls", double(calls_)},
            {"density_summation_max_relative_change", max_change_}};
  }

 private:
  // Why a later start: k_i made on the initial jump (a 4:1 spacing on Liu's tube) is the kernel
  // sum's error on that layout, and the particles next to it keep it after the jump has opened
  // into a fan, a contact and a shock; with u kept, the mismatch is entropy at the contact.
  static constexpr const char* start_help =
      "First step that may sum (the first multiple of every at or after it), which calibrates "
      "k_i (Eq. D3; 1: after the first step); before it the density is the continuity "
      "equation's. Later, k_i is made on the layout the start-up left rather than on the "
      "initial jump (Liu's tube: 26 at cfl 0.3)";
  long every_, start_;
  long steps_ = 0, calls_ = 0;
  double max_change_ = 0;  // largest |rho_new / rho - 1| over the run
  Scalars zeros_, w0_, dw0_, rho_new_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Stabilizer, DensitySummation, "density_summation",
    "Density from the particles' positions (the kernel sum, calibrated at the first "
    "summation), after every step (METHOD.md 8.6): the post-shock density the spacing gives",
    1, 2, 3);

}  // namespace cspm
