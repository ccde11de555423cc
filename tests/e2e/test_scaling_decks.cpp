// End to end on the scaling decks (share/decks/scaling/): every deck is valid (cspm check, the
// particle count its name gives, within 10 %; the 3D ones exactly), and the smallest tube runs.
#include <gtest/gtest.h>

#include <string>

#include "support.hpp"

namespace cspm {
namespace {

const std::string kScaling = std::string(CSPM_SOURCE_DIR) + "/share/decks/scaling/";

/// The particle count `cspm check` reports for a deck.
long checked_particles(const std::string& deck) {
  std::string out;
  EXPECT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " check " + kScaling + deck, &out), 0)
      << out;
  const auto at = out.find(" particles in ");
  if (at == std::string::npos) return -1;
  const auto start = out.find_last_not_of("0123456789", at - 1) + 1;
  return std::stol(out.substr(start, at - start));
}

TEST(ScalingDecks, TubesHaveTheirParticleCounts) {
  for (long n : {400, 800, 1600, 3200, 6400, 12800})
    EXPECT_EQ(checked_particles("shock_tube_1d_" + std::to_string(n) + ".ini"), n);
}

TEST(ScalingDecks, ExplosionsHaveAboutTheirParticleCounts) {
  for (const auto& [name, n] : {std::pair{"1e4", 1e4}, {"1e5", 1e5}, {"1e6", 1e6}}) {
    const long got = checked_particles(std::string("explosion_2d_") + name + ".ini");
    EXPECT_NEAR(double(got), n, 0.1 * n) << name;
  }
  // The 3D decks: a cubic lattice of (2 floor(1.5 / spacing))^3 points, 22^3 and 46^3.
  EXPECT_EQ(checked_particles("explosion_3d_1e4.ini"), 10648);
  EXPECT_EQ(checked_particles("explosion_3d_1e5.ini"), 97336);
}

TEST(ScalingDecks, SmallestTubeCompletes) {
  const std::string dir = test::scratch_dir("scaling_tube_400");
  std::string out;
  EXPECT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " run " + kScaling +
                                  "shock_tube_1d_400.ini -o " + dir + " --no-progress -q",
                              &out),
            0)
      << out;
}

}  // namespace
}  // namespace cspm
