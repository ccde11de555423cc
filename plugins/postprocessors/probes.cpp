// User-placed probes (DualSPHysics's MeasureTool): fields sampled at points and along lines over
// time, by a Shepard (kernel- and volume-weighted) average of the particles, into probes.csv.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/errors.hpp>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm_internal/number_text.hpp>
#include <cspm_internal/point_text.hpp>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cspm {
namespace {

constexpr const char* kFields[] = {"rho", "p", "u", "c", "vx", "vy", "vz"};
/// The most points a line may have: far more than a CSV column per point is good for, and few
/// enough that a mistyped count is an error rather than memory exhausted.
constexpr long kMaxLinePoints = 100000;

/// A point of this plugin's parameters.
template <int Dim>
Vec<Dim> point(const std::string& word, const std::string& key) {
  return parse_point<Dim>(word, "[postprocessor.probes]", key);
}

/// Samples, at each probe point y, f(y) = sum_j f_j V_j W(|y - x_j|, h_j) / sum_j V_j W(...) over
/// the owned particles j within the kernel's support of y (V_j = m_j / rho_j): Shepard's
/// normalisation makes a uniform field exact and a linear one first-order accurate; a point
/// that no particle's support reaches has no value (nan in probes.csv).
///
/// When: with `interval` unset at t = 0 and at each output time (the frames' times); with
/// interval = 0 after every step; with interval > 0 at t = 0 and after the first step that ends
/// at or after each multiple of it. A run that stops elsewhere (unstable, or t_end not a
/// multiple) is sampled once more at its final state. The time column is the step's end.
template <int Dim>
class Probes : public Postprocessor<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.string("points", "",
             "Probe points x[,y[,z]] (one coordinate per dimension, commas between them), "
             "separated by spaces");
    p.string("lines", "",
             "Probe lines 'x0,y0 x1,y1 N': N >= 2 points evenly spaced from the first point to "
             "the second, both included; several lines one after another");
    p.strings("fields", "p", "The fields sampled at each point")
        .choices({std::begin(kFields), std::end(kFields)});
    p.optional_real("interval",
                    "Sampling interval [s] of simulated time; 0: after every step; unset: at t = 0 "
                    "and the output times")
        .min(0);
    return p;
  }

  explicit Probes(const Params& p) : fields_(p.strings("fields")) {
    for (const auto& w : point_words(p.string("points")))
      points_.push_back(point<Dim>(w, "points"));
    const std::vector<std::string> l = point_words(p.string("lines"));
    if (l.size() % 3 != 0)
      throw InputError("[postprocessor.probes] lines: '" + p.string("lines") +
                       "' is not a list of 'start end N' triples");
    for (std::size_t k = 0; k < l.size(); k += 3) {
      const Vec<Dim> a = point<Dim>(l[k], "lines"), b = point<Dim>(l[k + 1], "lines");
      char* end = nullptr;
      errno = 0;
      const long n = std::strtol(l[k + 2].c_str(), &end, 10);
      if (*end != '\0' || errno != 0 || n < 2 || n > kMaxLinePoints)
        throw InputError("[postprocessor.probes] lines: the point count '" + l[k + 2] +
                         "' of line " + std::to_string(k / 3 + 1) + " is not an integer in [2, " +
                         std::to_string(kMaxLinePoints) + "]");
      for (long i = 0; i < n; ++i) points_.push_back(a + (b - a) * (double(i) / double(n - 1)));
    }
    for (const auto& f : fields_) {
      const int d = f == "vx" ? 0 : f == "vy" ? 1 : f == "vz" ? 2 : -1;
      if (d >= Dim)
        throw InputError("[postprocessor.probes] fields: '" + f + "' needs a dimension above " +
                         std::to_string(d) + " (the run is " + std::to_string(Dim) + "D)");
    }
    if (p.given("interval")) interval_ = p.real("interval");
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    kernel_ = &ctx.kernel;
    if (points_.empty()) {
      spdlog::warn("postprocessor probes: no points or lines given, nothing to sample");
      return;
    }
    sample(ctx.particles, 0.0);
  }

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>&, double t, double,
               bool output_time) override {
    if (points_.empty()) return;
    bool due = output_time;
    if (interval_ && *interval_ == 0) {
      due = true;
    } else if (interval_) {
      // The next multiple of the interval after the last sample, reached within round-off.
      const double next = *interval_ * (std::floor(last_t_ / *interval_ + 1e-9) + 1);
      due = t >= next * (1 - 1e-12);
    }
    if (due) sample(ps, t);
  }

  void finish(const Particles<Dim>& ps, const std::vector<Wall<Dim>>&, double t_final) override {
    if (!points_.empty() && t_final > last_t_) sample(ps, t_final);
  }

  void write(Json& summary, const std::string& output_dir) const override {
    if (points_.empty()) return;
    write_text_atomically((std::filesystem::path(output_dir) / "probes.csv").string(), csv());
    Json j = Json::object();
    j.set("method",
          "Shepard average of the particles within the kernel's support: sum f_j V_j W / sum V_j "
          "W, V_j = m_j / rho_j; nan where no particle's support reaches the point");
    j.set("file", "probes.csv");
    Json& f = j["fields"] = Json::array();
    for (const auto& name : fields_) f.push(name);
    j.set("interval", interval_ ? Json(*interval_) : Json());
    Json& pts = j["points"] = Json::array();
    for (const auto& x : points_) pts.push(std::vector<double>(x.data(), x.data() + Dim));
    j.set("samples", long(times_.size()));
    summary.set("probes", std::move(j));
  }

 private:
  using Cell = std::array<long, 3>;

  Cell cell_of(const Vec<Dim>& x, double size) const {
    // Far-away points share the outermost cells: a long cannot hold floor(1e20 / 0.05).
    constexpr double kMaxCell = 1e15;
    Cell c{0, 0, 0};
    for (int d = 0; d < Dim; ++d)
      c[std::size_t(d)] = long(std::clamp(std::floor(x[d] / size), -kMaxCell, kMaxCell));
    return c;
  }

  double field(const Particles<Dim>& ps, std::size_t f, Index j) const {
    const std::string& name = fields_[f];
    if (name == "rho") return ps.rho[j];
    if (name == "p") return ps.p[j];
    if (name == "u") return ps.u[j];
    if (name == "c") return ps.c[j];
    return ps.v(name == "vx" ? 0 : name == "vy" ? 1 : 2, j);
  }

  void sample(const Particles<Dim>& ps, double t) {
    const std::size_t np = points_.size(), nf = fields_.size(), width = nf + 1;
    const Index n = ps.n_owned;
    const double support = kernel_->support();
    const double reach = n ? support * ps.h.head(n).maxCoeff() : 0.0;  // the largest support
    // The points by cell of side `reach`: a particle looks at its own cell and the neighbours.
    std::vector<std::pair<Cell, std::size_t>> cells;
    Vec<Dim> lo = points_.front(), hi = points_.front();
    for (std::size_t k = 0; k < np; ++k) {
      if (reach > 0) cells.push_back({cell_of(points_[k], reach), k});
      lo = lo.cwiseMin(points_[k]);
      hi = hi.cwiseMax(points_[k]);
    }
    std::sort(cells.begin(), cells.end());
    // Per point the weighted sums of each field, then the sum of the weights.
    const auto chunk = [&](Index b, Index e) {
      std::vector<double> acc(np * width, 0.0);
      for (Index j = b; j < e; ++j) {
        const Vec<Dim> x = ps.x.col(j);
        const double r_j = support * ps.h[j];
        if (((x.array() < lo.array() - r_j) || (x.array() > hi.array() + r_j)).any()) continue;
        const Cell c = cell_of(x, reach);
        const int combos = Dim == 1 ? 3 : Dim == 2 ? 9 : 27;
        for (int m = 0; m < combos; ++m) {
          Cell q = c;
          for (int d = 0, mm = m; d < Dim; ++d, mm /= 3) q[std::size_t(d)] += mm % 3 - 1;
          auto it = std::lower_bound(cells.begin(), cells.end(), std::pair{q, std::size_t(0)});
          for (; it != cells.end() && it->first == q; ++it) {
            const std::size_t k = it->second;
            const double r = (points_[k] - x).norm();
            if (r >= r_j) continue;
            const double w = kernel_->w(r, ps.h[j]) * ps.m[j] / ps.rho[j];
            double* a = &acc[k * width];
            for (std::size_t f = 0; f < nf; ++f) a[f] += w * field(ps, f, j);
            a[nf] += w;
          }
        }
      }
      return acc;
    };
    const auto join = [](std::vector<double> a, const std::vector<double>& b) {
      for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
      return a;
    };
    const std::vector<double> sums =
        reach > 0 ? reduce(n, std::vector<double>(np * width, 0.0), chunk, join)
                  : std::vector<double>(np * width, 0.0);
    for (std::size_t k = 0; k < np; ++k)
      for (std::size_t f = 0; f < nf; ++f) {
        const double den = sums[k * width + nf];
        values_.push_back(den > 0 ? sums[k * width + f] / den : NAN);
      }
    times_.push_back(t);
    last_t_ = t;
  }

  void state(StateArchive& a) override {
    a.value("times", times_);
    a.value("values", values_);
    a.value("last_t", last_t_);
  }

  /// probes.csv: t, then per point k (in the order of `points`, then each line's) and field f
  /// the column f_k; "nan" where the point had no value.
  std::string csv() const {
    std::string out = "t";
    for (std::size_t k = 0; k < points_.size(); ++k)
      for (const auto& f : fields_) out += "," + f + "_" + std::to_string(k);
    out += "\n";
    const std::size_t w = points_.size() * fields_.size();
    for (std::size_t s = 0; s < times_.size(); ++s) {
      append_number(out, times_[s]);
      for (std::size_t i = 0; i < w; ++i) {
        out += ',';
        const double v = values_[s * w + i];
        if (std::isnan(v))
          out += "nan";  // what numpy, pandas and strtod read as NaN (an empty cell numpy cannot)
        else
          append_number(out, v);
      }
      out += "\n";
    }
    return out;
  }

  std::vector<std::string> fields_;
  std::vector<Vec<Dim>> points_;
  std::optional<double> interval_;
  const Kernel<Dim>* kernel_ = nullptr;
  std::vector<double> times_;
  std::vector<double> values_;  // [sample * points * fields + point * fields + field]
  double last_t_ = 0;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Postprocessor, Probes, "probes",
                     "Fields at user-placed points and lines over time, a Shepard average of the "
                     "particles (probes.csv, summary.json probes)",
                     1, 2, 3);

}  // namespace cspm
