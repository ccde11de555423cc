// Probe of a shock reflecting from a wall (1D Riemann scenes with a wall in the incident shock's
// path, METHOD.md section 2): measured incident and reflected plateaus beside the exact values.
#include <algorithm>
#include <cmath>
#include <cspm/exact/reflected_shock.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>

namespace cspm {
namespace {

/// The cell of study.csv: member `key` of summary.json's reflection_probe.
double probe_value(const Json& s, const char* key, bool reflected_only) {
  const Json* rp = s.find("reflection_probe");
  if (!rp) return NAN;
  if (reflected_only) {
    const Json *valid = rp->find("valid"), *exists = rp->find("reflected_shock_exists");
    if (!valid || !valid->boolean() || !exists || !exists->boolean()) return NAN;
  }
  const Json* v = rp->find(key);
  return v ? v->number() : NAN;
}

/// How it measures: p1 is the mean pressure of the particles in the middle half of the exact
/// incident plateau [contact, shock] at t = 0.9 t_arrival; p2 is the mean pressure of the
/// particles in the middle half of the exact reflected plateau [reflected shock, wall], averaged
/// over the steps in the second half of [t_arrival, t_end]. When the wall recedes too fast for a
/// reflected shock, it records instead the largest pressure next to the wall (within 5 local
/// spacings) once the wall moves. The exact incident state comes from the Riemann solver, the
/// reflected one from reflect_from_wall for the velocity the wall has.
template <int Dim>
class ReflectionProbe : public Postprocessor<Dim> {
 public:
  explicit ReflectionProbe(const Params&) {}

  static std::vector<StudyColumn> study_columns() {
    return {
        {"p1", "measured incident plateau pressure [Pa]",
         [](const Json& s) { return probe_value(s, "p1_measured", false); }},
        {"p2", "measured reflected plateau pressure [Pa]",
         [](const Json& s) { return probe_value(s, "p2_measured", false); }},
        {"p2_p1", "measured p2 / p1",
         [](const Json& s) { return probe_value(s, "p2_over_p1_measured", true); }},
        {"p2_p1_exact", "exact p2 / p1",
         [](const Json& s) { return probe_value(s, "p2_over_p1_exact", true); }},
    };
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    const auto gamma = ctx.eos.ideal_gamma();
    if (!ctx.scene.riemann || !gamma) return;
    const RiemannSetup& rs = *ctx.scene.riemann;
    const exact::RiemannSolver solver(rs.left, rs.right, *gamma);
    gamma_ = *gamma;
    t_end_ = ctx.t_end;
    x0_ = rs.x0;
    // The incident shock runs right (into the right state) or left; find the wall it meets.
    const bool right = !std::isnan(solver.right_shock_speed());
    const double speed = right ? solver.right_shock_speed() : solver.left_shock_speed();
    if (std::isnan(speed)) return;
    for (std::size_t w = 0; w < ctx.walls.size(); ++w) {
      const auto& wall = ctx.walls[w];
      if ((right && wall.normal[0] < 0 && wall.point[0] > rs.x0) ||
          (!right && wall.normal[0] > 0 && wall.point[0] < rs.x0))
        wall_ = int(w);
    }
    if (wall_ < 0) return;
    x_wall_ = ctx.walls[std::size_t(wall_)].point[0];
    shock_speed_ = speed;
    t_arrival_ = (x_wall_ - rs.x0) / speed;
    p0_ = right ? rs.right.p : rs.left.p;
    p_star_ = solver.star().p;
    u_star_ = solver.star().v;
    rho_star_ = right ? solver.star().rho_right : solver.star().rho_left;
  }

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t, double,
               bool) override {
    if (wall_ < 0) return;
    const Wall<Dim>& wall = walls[std::size_t(wall_)];
    if (std::isnan(p1_) && t >= 0.9 * t_arrival_) {
      const double contact = x0_ + u_star_ * t, shock = x0_ + shock_speed_ * t;
      const double q = 0.25 * (shock - contact);
      p1_ = mean_pressure(ps, contact + q, shock - q, &n1_);
      t1_ = t;
    }
    if (t < t_arrival_) return;
    const std::optional<UniformMotion<Dim>> motion = wall.uniform();
    if (!motion) {
      not_uniform_ = wall.motion_law;
      return;
    }
    if (std::isnan(wall_start_) || wall_start_ != std::min(motion->start, t_arrival_)) {
      // The wall's motion is now known: the exact reflection for the velocity it has.
      wall_velocity_ = std::isinf(motion->start) ? 0.0 : -wall.normal[0] * motion->velocity[0];
      wall_start_ = std::min(motion->start, t_arrival_);
      const exact::ReflectedShock r =
          exact::reflect_from_wall({rho_star_, std::abs(u_star_), p_star_}, wall_velocity_, gamma_);
      reflected_ = r.exists;
      p2_exact_ = r.p;
      reflected_speed_ = r.speed;
    }
    if (!reflected_) {  // largest pressure next to the receding wall, once it moves
      if (!(t > motion->start)) return;
      const double xw = wall.point[0] + wall.shift(t)[0];
      for (Index i = 0; i < ps.n_owned; ++i)
        if (std::abs(ps.x(0, i) - xw) < 5 * ps.volume(i) && !(ps.p[i] <= p_wall_max_))
          p_wall_max_ = ps.p[i];
      return;
    }
    // Reflected plateau between the exact reflected shock and the wall, averaged in time over
    // the second half of [t_arrival, t_end] (the wall rings: a single instant is noisy).
    if (t < 0.5 * (t_arrival_ + t_end_)) return;
    const double xw = wall.point[0] + wall.shift(t)[0];
    const double xs = x_wall_ + wall.normal[0] * std::abs(reflected_speed_) * (t - t_arrival_);
    const double q = 0.25 * (xw - xs);
    long n = 0;
    const double p = mean_pressure(ps, xs + q, xw - q, &n);
    if (n == 0) return;
    p2_sum_ += p;
    n2_ += n;
    ++samples2_;
    p2_ = p2_sum_ / double(samples2_);
    if (std::isnan(t2_)) t2_ = t;
  }

  void state(StateArchive& a) override {
    for (auto [name, v] : {std::pair{"p1", &p1_},
                           {"p2", &p2_},
                           {"t1", &t1_},
                           {"t2", &t2_},
                           {"p_wall_max", &p_wall_max_},
                           {"p2_sum", &p2_sum_},
                           {"p2_exact", &p2_exact_},
                           {"reflected_speed", &reflected_speed_},
                           {"wall_velocity", &wall_velocity_},
                           {"wall_start", &wall_start_}})
      a.value(name, *v);
    for (auto [name, v] : {std::pair{"n1", &n1_}, {"n2", &n2_}, {"samples2", &samples2_}})
      a.value(name, *v);
    a.value("reflected", reflected_);
    a.value("not_uniform", not_uniform_);
  }

  void finish(const Particles<Dim>&, const std::vector<Wall<Dim>>&, double t_final) override {
    t_final_ = t_final;
  }

  void write(Json& summary, const std::string&) const override {
    if (wall_ < 0) return;
    Json j = Json::object();
    j.set("method",
          "p1: mean p of the particles in the middle half of the exact incident plateau at 0.9 "
          "t_arrival; p2: the same over the exact reflected plateau [reflected shock, wall], "
          "averaged over the steps of the second half of [t_arrival, t_end]");
    j.set("wall", long(wall_));
    j.set("t_arrival_exact", t_arrival_);
    j.set("p0", p0_);
    j.set("p1_exact", p_star_);
    j.set("p1_measured", p1_);
    j.set("p1_time", t1_);
    j.set("p1_particles", n1_);
    j.set("wall_velocity", wall_velocity_);
    j.set("reflected_shock_exists", reflected_);
    if (reflected_) {
      j.set("p2_exact", p2_exact_);
      j.set("p2_over_p1_exact", p2_exact_ / p_star_);
      j.set("reflected_shock_speed_exact", reflected_speed_);
      j.set("p2_measured", p2_);
      j.set("p2_from_time", t2_);
      j.set("p2_samples", samples2_);
      j.set("p2_particles_per_sample", samples2_ ? double(n2_) / double(samples2_) : 0.0);
      j.set("p2_over_p1_measured", p2_ / p1_);
    } else {
      j.set("p_wall_max", p_wall_max_);
      j.set("p_wall_max_over_p1", p_wall_max_ / p1_);
    }
    j.set("valid", t_final_ >= t_arrival_ && !std::isnan(p1_) && not_uniform_.empty());
    if (!not_uniform_.empty())
      j.set("invalid_because",
            "the exact reflection is for a wall at one velocity, and motion "
            "law '" +
                not_uniform_ + "' is not");
    summary.set("reflection_probe", std::move(j));
  }

 private:
  double mean_pressure(const Particles<Dim>& ps, double a, double b, long* count) const {
    double sum = 0;
    *count = 0;
    for (Index i = 0; i < ps.n_owned; ++i)
      if (ps.x(0, i) >= std::min(a, b) && ps.x(0, i) <= std::max(a, b)) {
        sum += ps.p[i];
        ++*count;
      }
    return *count ? sum / double(*count) : NAN;
  }

  int wall_ = -1;  // the wall in the incident shock's path; -1: none, nothing to write
  double x0_ = 0, x_wall_ = 0, gamma_ = 1.4;
  double p0_ = 0, p_star_ = 0, rho_star_ = 0, u_star_ = 0, shock_speed_ = 0, t_arrival_ = 0;
  double p1_ = NAN, p2_ = NAN, t1_ = NAN, t2_ = NAN, p_wall_max_ = NAN;
  long n1_ = 0, n2_ = 0, samples2_ = 0;
  double p2_sum_ = 0, t_end_ = 0, t_final_ = 0;
  // Exact reflected state for the wall's velocity (computed when the wall's motion is known).
  bool reflected_ = false;
  double p2_exact_ = NAN, reflected_speed_ = NAN, wall_velocity_ = 0, wall_start_ = NAN;
  std::string not_uniform_;  // the wall's motion law, once it moved at more than one velocity
};

}  // namespace

CSPM_REGISTER_PLUGIN(Postprocessor, ReflectionProbe, "reflection_probe",
                     "Incident (p1) and reflected (p2) shock plateaus at the wall in the incident "
                     "shock's path, beside the exact values (summary.json reflection_probe)",
                     1);

}  // namespace cspm
