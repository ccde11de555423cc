// Probe of the pressure on walls over time: for each wall marked `probe`, the largest pressure
// of the particles within two local spacings of its face, at every step (wall_pressure.csv).
#include <algorithm>
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/wall_contact.hpp>
#include <cspm_internal/number_text.hpp>
#include <filesystem>

namespace cspm {
namespace {

/// A scan of the owned particles per probed wall and step; the peak over time, when and where
/// it happened go to summary.json (wall_pressure_probe), the time series to wall_pressure.csv.
template <int Dim>
class WallPressure : public Postprocessor<Dim> {
 public:
  explicit WallPressure(const Params&) {}

  static std::vector<StudyColumn> study_columns() {
    return {
        {"wall_peak_p", "the largest peak pressure over the probed walls [Pa]", [](const Json& s) {
           double peak = NAN;  // the largest over the probed walls that have one
           if (const Json* wp = s.find("wall_pressure_probe"))
             for (const auto& [k, w] : wp->items())
               if (const Json* p = w.find("peak_pressure"); p && std::isfinite(p->number()))
                 peak = std::isnan(peak) ? p->number() : std::max(peak, p->number());
           return peak;
         }}};
  }

  void initialize(const PostprocessContext<Dim>& ctx) override {
    for (std::size_t w = 0; w < ctx.walls.size(); ++w)
      if (ctx.walls[w].probe) {
        walls_.push_back(w);
        names_.push_back(ctx.walls[w].name);
      }
    peak_.assign(walls_.size(), 0.0);
    peak_t_.assign(walls_.size(), NAN);
    peak_x_.assign(walls_.size(), Vec<Dim>::Zero());
  }

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t, double,
               bool) override {
    if (walls_.empty()) return;
    // The largest p next to the wall (0 if none is larger) and the first particle that has it.
    struct Largest {
      double p;
      Index i;
    };
    const auto larger = [](Largest a, Largest b) {
      return a.p > b.p || (a.p == b.p && a.i < b.i) ? a : b;
    };
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall<Dim>& w = walls[walls_[k]];
      // The exact test only where screen_near lets a particle through.
      const auto scan = [&](Index b, Index e) {
        Largest best{0.0, -1};
        for (Index i0 = b; i0 < e; i0 += kScreenBlock) {
          const Index len = std::min(kScreenBlock, e - i0);
          double dn[kScreenBlock];
          char near[kScreenBlock] = {};
          const double dn_max = local_spacings(ps, i0, len, dn);
          screen_near(ps, w, t, 2.0, i0, len, dn, dn_max, char(1), near);
          for (Index q = 0; q < len; ++q) {
            if (!near[q]) continue;
            const Index i = i0 + q;
            const Vec<Dim> y = ps.x.col(i);
            const double d = w.distance(y, t);
            if ((w.two_sided ? std::abs(d) : d) >= 2 * dn[q] || !w.covers(y, t, dn[q])) continue;
            if (ps.p[i] > best.p) best = {ps.p[i], i};
          }
        }
        return best;
      };
      const Largest best = reduce(ps.n_owned, Largest{0.0, -1}, scan, larger);
      p_.push_back(best.p);
      if (best.i >= 0 && best.p > peak_[k]) {
        peak_[k] = best.p;
        peak_t_[k] = t;
        peak_x_[k] = ps.x.col(best.i);
      }
    }
    times_.push_back(t);
  }

  void state(StateArchive& a) override {
    a.value("times", times_);
    a.value("p", p_);
    a.value("peak", peak_);
    a.value("peak_t", peak_t_);
    a.value("peak_x", peak_x_);
  }

  void write(Json& summary, const std::string& output_dir) const override {
    if (walls_.empty()) return;
    write_text_atomically((std::filesystem::path(output_dir) / "wall_pressure.csv").string(),
                          csv());
    Json& list = summary["wall_pressure_probe"] = Json::array();
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      Json& j = list.push(Json::object());
      j.set("wall", names_[k]);
      j.set("method", "largest p of the particles within 2 local spacings of the wall's face");
      j.set("peak_pressure", peak_[k]);
      j.set("peak_time", peak_t_[k]);
      j.set("peak_position", std::vector<double>(peak_x_[k].data(), peak_x_[k].data() + Dim));
      j.set("series", "wall_pressure.csv");
    }
  }

 private:
  /// wall_pressure.csv: t, then the peak pressure of each probed wall.
  std::string csv() const {
    std::string out = "t";
    for (std::size_t k = 0; k < walls_.size(); ++k)
      out += ",p_max_wall" + std::to_string(walls_[k]);
    out += "\n";
    for (std::size_t s = 0; s < times_.size(); ++s) {
      append_number(out, times_[s]);
      for (std::size_t k = 0; k < walls_.size(); ++k) {
        out += ',';
        append_number(out, p_[s * walls_.size() + k]);
      }
      out += "\n";
    }
    return out;
  }

  std::vector<std::size_t> walls_;  // indices of the probed walls
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<double> p_;  // [step * probed walls + probed wall]: no allocation per step
  std::vector<double> peak_, peak_t_;
  std::vector<Vec<Dim>> peak_x_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Postprocessor, WallPressure, "wall_pressure",
                     "Peak pressure next to each wall marked probe, at every step "
                     "(summary.json wall_pressure_probe, wall_pressure.csv)",
                     1, 2, 3);

}  // namespace cspm
