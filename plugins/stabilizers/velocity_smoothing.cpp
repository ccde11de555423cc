// Velocity field smoothing (METHOD.md section 5, Eq. 31): after every step the Shepard average
// v_i <- sum_j v_j W'_ij V_j / sum_j W'_ij V_j (self term included) over h' = h_factor x h.
#include <algorithm>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>
#include <stdexcept>
#include <vector>

namespace cspm {
namespace {

/// Second, independent Shepard average of the velocity with its own smoothing length h'_i and
/// its own neighbour set (pairs use h'_ij = (h'_i + h'_j) / 2, like the main set). The new
/// velocities are gathered into a buffer and copied back, so the result depends neither on the
/// particle order nor on the thread count. Buffers are members: no allocation per step after
/// the first at the same particle count.
template <int Dim>
class VelocitySmoothing : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("h_factor", 0.6,
           "h' = h_factor x h: the field-smoothing length of Eq. 31 (calibrated on the 1D tube "
           "with h = one spacing, docs/validation/shock_tube_1d_fixed_wall.md; too large damps too "
           "much, <= 0.5 does nothing)")
        .positive();
    return p;
  }
  explicit VelocitySmoothing(const Params& p) : h_factor_(p.real("h_factor")) {}

  /// With the walls as in the rates (mirror ghosts, nothing through a plate), so a wall
  /// particle's average is not one-sided; at the end of the step.
  std::optional<NeighbourRequest> step_neighbours() const override {
    return NeighbourRequest{h_factor_, PairData::values};
  }

  void after_step(Particles<Dim>& ps, const Neighbours<Dim>& nb,
                  const StepContext<Dim>& ctx) override {
    if (!ctx.kernel)
      throw std::invalid_argument("velocity_smoothing: the step context has no kernel");
    const Kernel<Dim>& kernel = *ctx.kernel;
    const Index n = ps.n_owned;
    h_.resize(n);  // h' of the owned particles, for the self terms below
    if (zeros_.size() != n) zeros_.setZero(n);
    w0_.resize(n);
    dw0_.resize(n);
    v_new_.resize(Dim, n);
    volume_.resize(std::size_t(ps.size()));
    // Self terms W'(0, h'_i); then the averages into v_new_ (the old velocities are read
    // throughout), with the largest change; then copied back.
    for_each_range(n, [&](Index b, Index e) {
      h_.segment(b, e - b) = h_factor_ * ps.h.segment(b, e - b);
      kernel.evaluate(zeros_.data() + b, h_.data() + b, w0_.data() + b, dw0_.data() + b, e - b);
    });
    for_each_particle(ps.size(), [&](Index j) { volume_[std::size_t(j)] = ps.volume(j); });
    const auto average = [&](Index b, Index e) {
      double largest = 0;
      for (Index i = b; i < e; ++i) {
        const double self = w0_[i] * volume_[std::size_t(i)];
        Vec<Dim> num = self * ps.v.col(i);
        double den = self;
        for (const auto pair : nb.row(i)) {
          const Index j = pair.j();
          const double wv = pair.w() * volume_[std::size_t(j)];
          num += wv * ps.v.col(j);
          den += wv;
        }
        v_new_.col(i) = num / den;
        largest = std::max(largest, (v_new_.col(i) - ps.v.col(i)).norm());
      }
      return largest;
    };
    const double max_change =
        reduce(n, 0.0, average, [](double a, double b) { return std::max(a, b); });
    for_each_range(
        n, [&](Index b, Index e) { ps.v.middleCols(b, e - b) = v_new_.middleCols(b, e - b); });

    calls_ += 1;
    particle_updates_ += double(n);
    neighbours_ += double(nb.entries());
    max_change_ = std::max(max_change_, max_change);
  }

  void state(StateArchive& a) override {
    a.value("calls", calls_);
    a.value("particle_updates", particle_updates_);
    a.value("neighbours", neighbours_);
    a.value("max_change", max_change_);
  }
  std::map<std::string, double> statistics() const override {
    return {{"velocity_smoothing_calls", double(calls_)},
            {"velocity_smoothing_mean_neighbours",
             particle_updates_ > 0 ? neighbours_ / particle_updates_ : 0.0},
            {"velocity_smoothing_max_velocity_change", max_change_}};
  }

 private:
  double h_factor_;
  Scalars h_;  // h'_i of the owned particles
  Scalars zeros_, w0_, dw0_;
  Points<Dim> v_new_;
  std::vector<double> volume_;  // V_j = m_j / rho_j
  long calls_ = 0;
  double particle_updates_ = 0, neighbours_ = 0;  // sums over calls (self excluded)
  double max_change_ = 0;                         // largest |v_new - v| over the run
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Stabilizer, VelocitySmoothing, "velocity_smoothing",
    "Velocity field smoothing (Eq. 31): Shepard average of v over h' after every step", 1, 2, 3);

}  // namespace cspm
