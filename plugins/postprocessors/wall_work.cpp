// Work done by the gas on moving walls, for the energy balance in summary.json: the integral
// over time of p_wall (v_B . -n) A, p_wall from the particles in contact with the wall.
#include <cmath>
#include <cspm/plugin.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/wall_contact.hpp>

namespace cspm {
namespace {

/// A moving wall takes energy from the gas at the rate p A v_B . (-n) (n into the gas): a
/// receding wall is worked on, an advancing one works. Each step adds, per moving wall, the sum
/// over the particles on its gas side within one local spacing dn_i of p_i dn_i^(D-1) v_B . (-n)
/// dt (the particle's share of the face; in 1D the particle next to the wall), with the
/// particles at the end of the step and v_B at its midpoint (the live motion law's). It
/// extends summary.json's conservation.energy once a wall has moved.
template <int Dim>
class WallWork : public Postprocessor<Dim> {
 public:
  explicit WallWork(const Params&) {}

  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t_end_step,
               double dt, bool) override {
    // The wall's velocity at the step's midpoint, the particles where the step left them.
    const double t = t_end_step - 0.5 * dt;
    for (const Wall<Dim>& w : walls) {
      const double vn = w.velocity_at(t).dot(w.normal);
      if (vn == 0) continue;
      moved_ = true;
      const Vec<Dim> s = w.shift(t_end_step);
      double power = 0;
      for (Index i = 0; i < ps.n_owned; ++i) {
        const Vec<Dim> y = ps.x.col(i);
        const double dn = local_spacing(ps, i);
        double d = w.distance_at(y, s), rate = -vn;  // v_B . (-n), n into the particle's side
        if (w.two_sided && d < 0) {
          d = -d;
          rate = vn;
        }
        if (d < 0 || d >= dn || !w.covers_at(y, s)) continue;
        power += ps.p[i] * std::pow(dn, Dim - 1) * rate;
      }
      work_ += power * dt;
    }
  }

  void state(StateArchive& a) override {
    a.value("work", work_);
    a.value("moved", moved_);
  }

  void write(Json& summary, const std::string&) const override {
    Json* energy = summary.find("conservation") ? summary["conservation"].find("energy") : nullptr;
    if (!moved_ || !energy) return;
    const double initial = (*energy)["initial"].number(), final = (*energy)["final"].number();
    energy->set("wall_work", work_);
    energy->set("wall_work_method",
                "sum over steps of p_i dn_i^(D-1) v_B.(-n) dt over the "
                "particles within one spacing of a moving wall");
    energy->set("relative_drift_net_of_wall_work", (final + work_ - initial) / initial);
  }

 private:
  double work_ = 0;
  bool moved_ = false;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Postprocessor, WallWork, "wall_work",
                     "Work of the gas on the moving walls, and the energy drift net of it "
                     "(summary.json conservation.energy)",
                     1, 2, 3);

}  // namespace cspm
