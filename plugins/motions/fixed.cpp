// Motion law "fixed": the wall stays where the scene or the deck puts it.
// (The walls of every scene unless it or the deck gives them another law.)
#include <cspm/plugin.hpp>
#include <cspm/wall_motion.hpp>

namespace cspm {
namespace {

template <int Dim>
class Fixed : public WallMotion<Dim> {
 public:
  explicit Fixed(const Params&) {}
  Vec<Dim> shift(double) const override { return Vec<Dim>::Zero(); }
  Vec<Dim> velocity(double) const override { return Vec<Dim>::Zero(); }
  std::string describe() const override { return "fixed"; }
  std::optional<UniformMotion<Dim>> uniform() const override { return UniformMotion<Dim>{}; }
};

}  // namespace

CSPM_REGISTER_PLUGIN(WallMotion, Fixed, "fixed", "The wall does not move", 1, 2, 3);

}  // namespace cspm
