// Velocity field smoothing (METHOD.md section 5, Eq. 31): after every step the Shepard average
// v_i <- sum_j v_j W'_ij V_j / sum_j W'_ij V_j (self term included) over h' = h_factor x h.
#include <algorithm>
#include <cspm/big_vector.hpp>
#include <cspm/parallel.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm/verlet_list.hpp>
#include <stdexcept>
#include <vector>

namespace cspm {
namespace {

/// Second, independent Shepard average of the velocity with its own smoothing length h'_i and
/// its own neighbour set (pairs use h'_ij = (h'_i + h'_j) / 2, like the main set; a Verlet list
/// with the run's skin). The new
/// velocities are gathered into a buffer and copied back, so the result depends neither on the
/// particle order nor on the thread count. Buffers are members: no allocation per step after
/// the first at the same particle count.
template <int Dim>
class VelocitySmoothing : public Stabilizer<Dim> {
 public:
  explicit VelocitySmoothing(const Params& p) : h_factor_(p.real("h_factor")) {}

  void after_step(Particles<Dim>& ps, const StepContext<Dim>& ctx) override {
    if (!ctx.kernel || !(ctx.search || ctx.wall_search))
      throw std::invalid_argument(
          "velocity_smoothing: the step context has no kernel or neighbour search");
    const Kernel<Dim>& kernel = *ctx.kernel;
    const Index n = ps.n_owned;
    // With the walls as in the rates (mirror ghosts, nothing through a plate) when the run
    // provides them, so a wall particle's average is not one-sided; at the end of the step.
    if (ctx.wall_search)  // the ghosts go into ps
      ctx.wall_search->build(ps, ctx.t + ctx.dt, h_factor_, PairData::values, nb_);
    // h' of every point for a search of its own; with the wall search (which scales its own),
    // of the owned particles only, for the self terms below.
    if (!ctx.wall_search) {
      resize_big(h_, ps.size(), 1);
      parallel_chunks(ps.size(), [&](Index b, Index e) {
        h_.segment(b, e - b) = h_factor_ * ps.h.segment(b, e - b);
      });
      verlet_.update(*ctx.search, ps.x, h_, kernel.support(), ctx.neighbour_skin, n, 0, nb_,
                     nullptr, &kernel, PairData::values);
    } else {
      resize_big(h_, n, 1);
    }

    if (zeros_.size() != n) zero_big(zeros_, n, 1);
    resize_big(w0_, n, 1);
    resize_big(dw0_, n, 1);
    resize_big(v_new_, Dim, n);
    volume_.resize(std::size_t(ps.size()));
    double max_change = 0;
    parallel_region([&](int t, int nt) {
      const Index b = chunk_begin(n, t, nt), e = chunk_begin(n, t + 1, nt);
      if (ctx.wall_search) h_.segment(b, e - b) = h_factor_ * ps.h.segment(b, e - b);
      points_of(n, ps.size(), t, nt, [&](Index first, Index last) {
        for (Index j = first; j < last; ++j) volume_[std::size_t(j)] = ps.volume(j);
      });
      // Self terms W'(0, h'_i) of the thread's particles.
      kernel.evaluate(zeros_.data() + b, h_.data() + b, w0_.data() + b, dw0_.data() + b, e - b);
      region_barrier();
      double mine = 0;  // the largest change among this thread's particles
      for (Index i = b; i < e; ++i) {
        const double self = w0_[i] * volume_[std::size_t(i)];
        Vec<Dim> num = self * ps.v.col(i);
        double den = self;
        for (Index e = nb_.offset[std::size_t(i)]; e < nb_.offset[std::size_t(i) + 1]; ++e) {
          const Index j = nb_.j[std::size_t(e)];
          const double wv = nb_.w[std::size_t(e)] * volume_[std::size_t(j)];
          num += wv * ps.v.col(j);
          den += wv;
        }
        v_new_.col(i) = num / den;
        mine = std::max(mine, (v_new_.col(i) - ps.v.col(i)).norm());
      }
#pragma omp critical(cspm_velocity_smoothing)
      max_change = std::max(max_change, mine);
      region_barrier();  // every thread has read the old velocities
      for (Index i = b; i < e; ++i) ps.v.col(i) = v_new_.col(i);
    });

    calls_ += 1;
    particle_updates_ += double(n);
    neighbours_ += n > 0 ? double(nb_.offset[std::size_t(n)] - nb_.offset[0]) : 0.0;
    max_change_ = std::max(max_change_, max_change);
  }

  std::map<std::string, double> statistics() const override {
    return {{"velocity_smoothing_calls", double(calls_)},
            {"velocity_smoothing_mean_neighbours",
             particle_updates_ > 0 ? neighbours_ / particle_updates_ : 0.0},
            {"velocity_smoothing_max_velocity_change", max_change_}};
  }

 private:
  double h_factor_;
  VerletList<Dim> verlet_;  // without the run's wall search (unit tests): candidates of the h' set
  Neighbours<Dim> nb_;      // the h' neighbour set (self excluded, as in the main set)
  Scalars h_;               // h'_i of ps's points (with a wall search: of the owned ones)
  Scalars zeros_, w0_, dw0_;
  Points<Dim> v_new_;
  std::vector<double> volume_;  // V_j = m_j / rho_j
  long calls_ = 0;
  double particle_updates_ = 0, neighbours_ = 0;  // sums over calls (self excluded)
  double max_change_ = 0;                         // largest |v_new - v| over the run
};

}  // namespace

void register_velocity_smoothing(Registry& r) {
  ParamList p;
  p.real("h_factor", 0.6,
         "h' = h_factor x h: the field-smoothing length of Eq. 31 (calibrated on the 1D tube "
         "with h = one spacing, see README; too large damps too much, <= 0.5 does nothing)")
      .positive();
  register_plugin<Stabilizer, VelocitySmoothing, 1, 2, 3>(
      r, "velocity_smoothing",
      "Velocity field smoothing (Eq. 31): Shepard average of v over h' after every step",
      std::move(p));
}

}  // namespace cspm
