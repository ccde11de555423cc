// Motion law "free_piston": a rigid wall of mass M per unit area moved by the gas, M dv/dt =
// -(p_front - p_back) n (n into the front gas), two-way coupled: the gas sees the wall, the
// wall the gas's pressure on its faces after each step (Lagrange's ballistic problem).
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/plugin.hpp>
#include <cspm/wall_motion.hpp>
#include <filesystem>
#include <vector>

#include "vectors.hpp"

namespace cspm {
namespace {

template <int Dim>
class FreePiston : public WallMotion<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("mass", std::nullopt, "M: its mass per unit area [kg/m^2]").positive();
    p.real("back_pressure", 0,
           "The pressure behind a one-sided wall, on the face without gas [Pa] (0: vacuum)")
        .min(0);
    p.real("release", 0, "Held at rest until this time [s]").min(0);
    return p;
  }
  explicit FreePiston(const Params& p)
      : mass_(p.real("mass")), back_(p.real("back_pressure")), release_(p.real("release")) {}

  Vec<Dim> shift(double t) const override {
    const Segment& g = at(t);
    const double tau = t - g.t0;
    return g.s0 + tau * g.v0 + 0.5 * tau * tau * g.a;
  }
  Vec<Dim> velocity(double t) const override {
    const Segment& g = at(t);
    return g.v0 + (t - g.t0) * g.a;
  }
  std::string describe() const override {
    return "free_piston: mass " + motion::text(mass_) + " kg/m^2 per unit area, pushed by the " +
           "gas from t = " + motion::text(release_) + " s, back pressure " + motion::text(back_) +
           " Pa";
  }
  bool coupled() const override { return true; }

  /// The acceleration from the pressures at load.t holds over the next step (explicit in time,
  /// first order: the gas of the step sees the wall where the law put it before the step).
  void advance(const WallLoad<Dim>& load) override {
    const double front = std::isnan(load.p_front) ? 0.0 : load.p_front;
    const double back = std::isnan(load.p_back) ? back_ : load.p_back;
    Segment next{load.t, shift(load.t), velocity(load.t), Vec<Dim>::Zero()};
    if (load.t >= release_) next.a = -(front - back) / mass_ * load.normal;
    previous_ = current_;
    current_ = next;
    rows_.push_back({load.t, next.s0, next.v0, front, back});
  }

  void state(StateArchive& a) override {
    for (Segment* g : {&previous_, &current_}) {
      a.value("segment.t0", g->t0);
      a.value("segment.s0", g->s0);
      a.value("segment.v0", g->v0);
      a.value("segment.a", g->a);
    }
    a.each("rows", rows_, [&](Row& r) {
      a.value("row.t", r.t);
      a.value("row.s", r.s);
      a.value("row.v", r.v);
      a.value("row.p_front", r.p_front);
      a.value("row.p_back", r.p_back);
    });
  }

  void write(Json& wall, const std::string& output_dir) const override {
    const std::string file = "free_piston_" + wall["name"].string() + ".csv";
    std::string csv = "t";
    for (const char* q : {"shift", "velocity"})
      for (int d = 0; d < Dim; ++d) csv += "," + std::string(q) + "_" + std::to_string(d + 1);
    csv += ",p_front,p_back\n";
    char buf[64];
    const auto num = [&](double x) {
      std::snprintf(buf, sizeof buf, "%.12g", x);
      csv += buf;
    };
    for (const Row& r : rows_) {
      num(r.t);
      for (const Vec<Dim>* v : {&r.s, &r.v})
        for (int d = 0; d < Dim; ++d) {
          csv += ",";
          num((*v)[d]);
        }
      csv += ",";
      num(r.p_front);
      csv += ",";
      num(r.p_back);
      csv += "\n";
    }
    write_text_atomically((std::filesystem::path(output_dir) / file).string(), csv);
    wall.set("mass_per_area", mass_);
    if (!rows_.empty()) {
      wall.set("final_shift", motion::json<Dim>(rows_.back().s));
      wall.set("final_velocity", motion::json<Dim>(rows_.back().v));
    }
    wall.set("trajectory", file);
    wall.set("method",
             "M dv/dt = -(p_front - p_back) n with the mean pressure of the particles within one "
             "spacing of each face, constant over each step from its start");
  }

 private:
  /// Constant acceleration a from t0, where the wall is at s0 moving at v0.
  struct Segment {
    double t0 = 0;
    Vec<Dim> s0 = Vec<Dim>::Zero(), v0 = Vec<Dim>::Zero(), a = Vec<Dim>::Zero();
  };
  struct Row {
    double t;
    Vec<Dim> s, v;
    double p_front, p_back;
  };
  /// The segment of time t: the last step's for times before the current one began.
  const Segment& at(double t) const { return t < current_.t0 ? previous_ : current_; }

  double mass_, back_, release_;
  Segment previous_, current_;
  std::vector<Row> rows_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    WallMotion, FreePiston, "free_piston",
    "A rigid wall of mass M per unit area moved by the gas's pressure on its faces "
    "(two-way coupled)",
    1, 2, 3);

}  // namespace cspm
