// Example out-of-tree plugin: motion/accelerated, a wall at rest until t0 that then speeds up at
// a constant acceleration a: shift = a (t - t0)^2 / 2, velocity = a (t - t0), for t > t0.
// The model of a cspm plugin: one class template on the dimension, its parameters, one line
// that registers it.
#include <cspm/plugin.hpp>       // CSPM_REGISTER_PLUGIN, ParamList
#include <cspm/wall_motion.hpp>  // WallMotion<Dim>: the interface this plugin implements
#include <string>
#include <vector>

namespace {

// The core constructs one instance per wall that names it ([wall.NAME] motion = accelerated)
// from the validated keys of that section, and asks it where the wall is and how fast it moves
// at any time (treatments, mirror ghosts, the monitor, the outputs ask, many times per step).
template <int Dim>
class Accelerated : public cspm::WallMotion<Dim> {
 public:
  // The keys it accepts in the wall's section (typed, with defaults, ranges and docs): the deck
  // is checked against them, and `cspm plugins accelerated` shows them.
  static cspm::ParamList params() {
    cspm::ParamList p;
    p.reals("acceleration", std::nullopt, "a [m/s^2], one number per dimension");
    p.real("start", 0, "t0: when it starts to move [s]").min(0);
    return p;
  }
  explicit Accelerated(const cspm::Params& p) : t0_(p.real("start")) {
    const std::vector<double>& a = p.reals("acceleration");
    if (a.size() != std::size_t(Dim))  // "key: ..." lets the core point at the key's line
      throw cspm::InputError("acceleration: expected " + std::to_string(Dim) + " numbers");
    for (int d = 0; d < Dim; ++d) a_[d] = a[std::size_t(d)];
  }

  cspm::Vec<Dim> shift(double t) const override {
    const double tau = t > t0_ ? t - t0_ : 0.0;
    return 0.5 * tau * tau * a_;
  }
  cspm::Vec<Dim> velocity(double t) const override { return (t > t0_ ? t - t0_ : 0.0) * a_; }
  std::string describe() const override {
    return "accelerated from t = " + std::to_string(t0_) + " s";
  }

 private:
  cspm::Vec<Dim> a_ = cspm::Vec<Dim>::Zero();
  double t0_;
};

}  // namespace

// Registers the plugin: its family, class, name, a one-line description and the dimensions it is
// built for. The library's descriptor, which the loader checks before using it, is added by
// cspm_add_plugin (CMakeLists.txt) from these lines.
CSPM_REGISTER_PLUGIN(WallMotion, Accelerated, "accelerated",
                     "A wall speeding up at a constant acceleration from a start time (example "
                     "plugin)",
                     1, 2, 3);
