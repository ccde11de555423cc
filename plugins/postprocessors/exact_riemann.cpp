// Comparison with the scene's exact Riemann solution at t_final (METHOD.md section 7): mean
// absolute errors of rho, v, p, u over the particles inside a window (summary.json exact_riemann),
// and the exact solution itself on a fine grid of the tube (exact.csv, for plots).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm_internal/number_text.hpp>
#include <filesystem>

namespace cspm {
namespace {

/// Samples the exact solution at each particle in the window and averages |f_i - f_exact(x_i)|
/// over those particles (a particle-mean L1 error). The window is [verify] window, or else the
/// region the disturbances from the tube's ends have not reached, [x_min + (v_L + c_L) t,
/// x_max + (v_R - c_R) t].
template <int Dim>
class ExactRiemann : public Postprocessor<Dim> {
 public:
  explicit ExactRiemann(const Params&) {}

  static std::vector<StudyColumn> study_columns() {
    std::vector<StudyColumn> cols;
    for (const char* f : {"rho", "v", "p", "u"})
      cols.push_back({std::string("l1_") + f,
                      std::string("mean |") + f + " - " + f + "_exact| in the window (SI)",
                      [f](const Json& s) -> double {
                        const Json* ex = s.find("exact_riemann");
                        if (!ex || !ex->find("valid") || !ex->find("valid")->boolean()) return NAN;
                        const Json* e = ex->find("mean_abs_error");
                        const Json* v = e ? e->find(f) : nullptr;
                        return v ? v->number() : NAN;
                      }});
    return cols;
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    if (!ctx.scene.riemann) return;
    setup_ = *ctx.scene.riemann;
    active_ = true;
    gamma_ = ctx.eos.ideal_gamma();
    window_ = ctx.window;
    if (!gamma_) {
      spdlog::warn("the exact Riemann comparison needs an ideal gas; skipped");
      note_ = "the exact Riemann solution needs an ideal gas";
    }
  }

  void finish(const Particles<Dim>& ps, const std::vector<Wall<Dim>>&, double t) override {
    if (active_ && gamma_) compare(ps, t);
  }

  void write(Json& summary, const std::string& output_dir) const override {
    if (!active_) return;
    // Only with a valid comparison: then summary.json vouches for the file, and a plot script
    // can tell it from an exact.csv that an earlier run left in the same folder.
    if (valid_)
      write_text_atomically((std::filesystem::path(output_dir) / "exact.csv").string(),
                            exact_csv());
    Json ex = Json::object();
    ex.set("valid", valid_);
    ex.set("note", note_);
    ex.set("window", std::vector<double>{x_min_, x_max_});
    ex.set("particles_in_window", particles_);
    ex.set("mean_abs_error", errors_);
    summary.set("exact_riemann", std::move(ex));
  }

  std::map<std::string, double> errors() const override {
    return valid_ ? errors_ : std::map<std::string, double>{};
  }

 private:
  void compare(const Particles<Dim>& ps, double t) {
    if (!(t > 0)) {
      note_ = "t = 0";
      return;
    }
    const RiemannSetup& rs = setup_;
    const double gamma = *gamma_;
    const exact::RiemannSolver solver(rs.left, rs.right, gamma);
    const double cl = std::sqrt(gamma * rs.left.p / rs.left.rho);
    const double cr = std::sqrt(gamma * rs.right.p / rs.right.rho);
    if (window_.empty()) {
      x_min_ = rs.x_min + (rs.left.v + cl) * t;
      x_max_ = rs.x_max + (rs.right.v - cr) * t;
      note_ = "window: the region the ends have not reached";
      if (rs.x0 + solver.leftmost_speed() * t < x_min_ ||
          rs.x0 + solver.rightmost_speed() * t > x_max_) {
        note_ = "the waves of the Riemann problem have reached the ends; give [verify] window";
        return;
      }
    } else {
      x_min_ = window_[0];
      x_max_ = window_[1];
      note_ = "window from [verify] window";
    }
    double e_rho = 0, e_v = 0, e_p = 0, e_u = 0;
    for (Index i = 0; i < ps.n_owned; ++i) {
      const double x = ps.x(0, i);
      if (x < x_min_ || x > x_max_) continue;
      const exact::GasState s = solver.sample((x - rs.x0) / t);
      e_rho += std::abs(ps.rho[i] - s.rho);
      e_v += std::abs(ps.v(0, i) - s.v);
      e_p += std::abs(ps.p[i] - s.p);
      e_u += std::abs(ps.u[i] - solver.internal_energy(s));
      ++particles_;
    }
    if (particles_ == 0) {
      note_ = "no particle inside the window";
      return;
    }
    const double n = double(particles_);
    errors_ = {{"rho", e_rho / n}, {"v", e_v / n}, {"p", e_p / n}, {"u", e_u / n}};
    valid_ = true;
    t_ = t;
  }

  /// exact.csv: x,rho,v,p,u of the exact solution at t_final on kExactPoints evenly spaced
  /// points from the tube's left end to its right end (the window is in summary.json). Fine
  /// enough that a discontinuity is a vertical step at plot scale.
  std::string exact_csv() const {
    constexpr int kExactPoints = 2001;
    const RiemannSetup& rs = setup_;
    const exact::RiemannSolver solver(rs.left, rs.right, *gamma_);
    std::string out = "x,rho,v,p,u\n";
    for (int k = 0; k < kExactPoints; ++k) {
      const double x = rs.x_min + (rs.x_max - rs.x_min) * k / (kExactPoints - 1);
      const exact::GasState s = solver.sample((x - rs.x0) / t_);
      for (const double value : {x, s.rho, s.v, s.p, solver.internal_energy(s)}) {
        append_number(out, value);
        out += ',';
      }
      out.back() = '\n';
    }
    return out;
  }

  bool active_ = false;  // the scene is a Riemann problem: summary.json has exact_riemann
  RiemannSetup setup_;
  std::optional<double> gamma_;
  std::vector<double> window_;
  bool valid_ = false;
  std::string note_;  // why not valid, or how the window was chosen
  double x_min_ = 0, x_max_ = 0;
  double t_ = 0;  // of the comparison, when valid
  long particles_ = 0;
  std::map<std::string, double> errors_;  // rho, v, p, u
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Postprocessor, ExactRiemann, "exact_riemann",
    "Mean |f - f_exact| of rho, v, p, u at t_final against the scene's exact Riemann solution, in "
    "[verify] window or where the ends have not reached (summary.json exact_riemann)",
    1);

}  // namespace cspm
