// Motion law "harmonic": an oscillating piston, shift = a (1 - cos(2 pi f (t - t0))) from t0,
// so it starts at rest and swings between its point and point + 2a.
#include <cmath>
#include <cspm/plugin.hpp>
#include <cspm/wall_motion.hpp>
#include <numbers>

#include "vectors.hpp"

namespace cspm {
namespace {

template <int Dim>
class Harmonic : public WallMotion<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.reals("amplitude", std::nullopt,
            "a [m], one number per dimension: the wall swings from its point to point + 2a");
    p.real("frequency", std::nullopt, "f [Hz]").positive();
    p.real("start", 0, "t0: when it starts to swing [s]").min(0);
    return p;
  }
  explicit Harmonic(const Params& p)
      : a_(motion::vector<Dim>(p, "amplitude")),
        omega_(2 * std::numbers::pi * p.real("frequency")),
        t0_(p.real("start")) {}

  Vec<Dim> shift(double t) const override {
    return t > t0_ ? Vec<Dim>(a_ * (1 - std::cos(omega_ * (t - t0_)))) : Vec<Dim>::Zero();
  }
  Vec<Dim> velocity(double t) const override {
    return t > t0_ ? Vec<Dim>(a_ * omega_ * std::sin(omega_ * (t - t0_))) : Vec<Dim>::Zero();
  }
  std::string describe() const override {
    return "harmonic: a (1 - cos(2 pi f (t - " + motion::text(t0_) +
           "))), a = " + motion::text<Dim>(a_) +
           " m, f = " + motion::text(omega_ / (2 * std::numbers::pi)) + " Hz";
  }

 private:
  Vec<Dim> a_;
  double omega_, t0_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(WallMotion, Harmonic, "harmonic",
                     "An oscillating wall: a (1 - cos(2 pi f t)), starting at rest", 1, 2, 3);

}  // namespace cspm
