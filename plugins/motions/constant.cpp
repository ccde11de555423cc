// Motion law "constant": one velocity from a start time, or from the moment the incident shock
// arrives (the paper's moving wall, section 7.1.3): shift = v (t - t_start) for t > t_start.
#include <cmath>
#include <cspm/plugin.hpp>
#include <cspm/wall_motion.hpp>
#include <limits>

#include "vectors.hpp"

namespace cspm {
namespace {

template <int Dim>
class Constant : public WallMotion<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.reals("velocity", std::nullopt, "Velocity once it moves [m/s], one number per dimension");
    p.string("start", "0",
             "When it starts to move: a time [s], 'shock' (when the incident shock arrives: a "
             "particle within 2h has p above trigger_ratio x its initial p) or 'never'");
    p.real("trigger_ratio", 1.5, "Pressure ratio that signals the shock's arrival (start = shock)")
        .positive();
    return p;
  }
  explicit Constant(const Params& p)
      : velocity_(motion::vector<Dim>(p, "velocity")), ratio_(p.real("trigger_ratio")) {
    const std::string& s = p.string("start");
    if (s == "shock") {
      on_shock_ = !velocity_.isZero();
    } else if (s != "never") {
      std::size_t used = 0;
      double t = -1;
      try {
        t = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !(t >= 0) || !std::isfinite(t))
        throw InputError("start: '" + s + "' is not a time >= 0, 'shock' or 'never'");
      start_ = t;
    }
  }

  Vec<Dim> shift(double t) const override {
    return t > start_ ? Vec<Dim>(velocity_ * (t - start_)) : Vec<Dim>::Zero();
  }
  Vec<Dim> velocity(double t) const override { return t >= start_ ? velocity_ : Vec<Dim>::Zero(); }
  std::string describe() const override {
    if (velocity_.isZero() || (std::isinf(start_) && !on_shock_)) return "constant: at rest";
    return "constant: moves at " + motion::text<Dim>(velocity_) + " m/s from " +
           (std::isfinite(start_) ? "t = " + motion::text(start_) + " s"
                                  : std::string("the shock's arrival"));
  }
  double shock_trigger() const override { return on_shock_ && std::isinf(start_) ? ratio_ : 0; }
  void start(double t) override { start_ = t; }
  void state(StateArchive& a) override { a.value("start", start_); }  // set by the shock
  std::optional<UniformMotion<Dim>> uniform() const override {
    return UniformMotion<Dim>{velocity_, start_};
  }
  void write(Json& wall, const std::string&) const override {
    wall.set("velocity", motion::json<Dim>(velocity_));
    wall.set("start_time", start_);
  }

 private:
  Vec<Dim> velocity_;
  double ratio_;
  bool on_shock_ = false;
  double start_ = std::numeric_limits<double>::infinity();
};

}  // namespace

CSPM_REGISTER_PLUGIN(WallMotion, Constant, "constant",
                     "One velocity from a start time or from the incident shock's arrival", 1, 2,
                     3);

}  // namespace cspm
