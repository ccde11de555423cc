// The screened wall loops, find_wall_contacts, StabilityMonitor::check and the wall pressure
// probe, against the exact per-particle tests they screen for: many particles around fixed,
// moving and two-sided walls.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cspm/eos.hpp>
#include <cspm/kernel.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/wall_contact.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../../core/src/monitor.hpp"
#include "support.hpp"

namespace {

/// The wall_pressure postprocessor on walls ws, fed as the run feeds it: observe(ps, walls, t)
/// after a step, csv() the wall_pressure.csv it writes at the end.
class WallPressureProbe {
 public:
  explicit WallPressureProbe(const std::vector<cspm::Wall<2>>& ws)
      : walls_(ws), pp_(cspm::test::make<cspm::Postprocessor, 2>("wall_pressure")) {
    const auto eos = cspm::test::make<cspm::EquationOfState, 2>("ideal_gas");
    const cspm::Particles<2> none;
    const cspm::SceneSetup<2> scene;
    const std::vector<double> times{1.0}, window;
    const auto kernel = cspm::test::make<cspm::Kernel, 2>("cubic_spline");
    pp_->initialize({none, walls_, scene, *eos, 1.0, times, window, "", *kernel});
  }
  void observe(const cspm::Particles<2>& ps, const std::vector<cspm::Wall<2>>& ws, double t) {
    pp_->observe(ps, ws, t, 0.0, false);
  }
  std::string csv() const {
    const std::string dir = cspm::test::scratch_dir("wall_screens_probe");
    cspm::Json summary = cspm::Json::object();
    pp_->write(summary, dir);
    return cspm::test::read_text(dir + "/wall_pressure.csv");
  }

 private:
  std::vector<cspm::Wall<2>> walls_;
  std::unique_ptr<cspm::Postprocessor<2>> pp_;
};

}  // namespace

namespace {

using cspm::Index;
using cspm::Particles;
using cspm::Vec;
using cspm::Wall;

Wall<2> wall(const char* name, Vec<2> point, Vec<2> normal, double half_extent = INFINITY) {
  Wall<2> w;
  w.name = name;
  w.point = point;
  w.normal = normal.normalized();
  w.half_extent = half_extent;
  return w;
}

/// A one-sided wall on the left, a top wall moving down from t = 0.1, a two-sided plate and a
/// slanted finite wall.
std::vector<Wall<2>> walls() {
  Wall<2> top = wall("top", {0, 1}, {0, -1});
  cspm::test::move_at(top, Vec<2>(0, -0.5), 0.1);
  Wall<2> plate = wall("plate", {0.3, 0}, {-1, 0}, 0.4);
  plate.two_sided = true;
  return {wall("left", {-1, 0}, {1, 0}), top, plate, wall("slanted", {0, -1}, {0.6, 0.8}, 0.5)};
}

/// n particles in [-1.1, 1.1]^2 of spacing about 0.02 (masses vary, so dn_i does), every tenth
/// one exactly dn_i from the left wall, another 2 dn_i from it, another on the plate's plane (the
/// screens' thresholds).
Particles<2> cloud(Index n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-1.1, 1.1), mass(0.5, 2.0);
  Particles<2> ps;
  ps.resize(n);
  for (Index i = 0; i < n; ++i) {
    ps.x.col(i) = Vec<2>(pos(rng), pos(rng));
    ps.m[i] = 4e-4 * mass(rng);
    ps.rho[i] = ps.u[i] = ps.p[i] = ps.c[i] = 1;
    ps.h[i] = 0.026;
    const double dn = cspm::local_spacing(ps, i);
    if (i % 10 == 0) ps.x(0, i) = -1 + dn;
    if (i % 10 == 3) ps.x(0, i) = -1 + 2 * dn;
    if (i % 10 == 5) ps.x(0, i) = 0.3;
  }
  return ps;
}

TEST(WallScreens, ContactsAreThoseOfTheExactTest) {
  const auto ws = walls();
  const Particles<2> ps = cloud(3000, 5);
  for (const double t : {0.0, 0.3})
    for (const double reach : {0.5, 1.0, 2.0}) {
      SCOPED_TRACE("t = " + std::to_string(t) + ", reach " + std::to_string(reach));
      std::vector<cspm::WallContact<2>> got, want;
      cspm::find_wall_contacts(ps, ws, t, reach, got);
      for (Index i = 0; i < ps.n_owned; ++i)
        for (std::size_t w = 0; w < ws.size(); ++w) {
          const Vec<2> y = ps.x.col(i);
          const double dn = cspm::local_spacing(ps, i);
          double d = ws[w].distance(y, t);
          Vec<2> n = ws[w].normal;
          if (ws[w].two_sided && d < 0) {
            d = -d;
            n = -n;
          }
          if (d < reach * dn && ws[w].covers(y, t, dn))
            want.push_back({i, int(w), d, dn, n, ws[w].velocity_at(t)});
        }
      ASSERT_EQ(got.size(), want.size());
      EXPECT_GT(want.size(), 100u);
      for (std::size_t k = 0; k < want.size(); ++k) {
        EXPECT_EQ(got[k].particle, want[k].particle);
        EXPECT_EQ(got[k].wall, want[k].wall);
        EXPECT_EQ(got[k].distance, want[k].distance);
        EXPECT_EQ(got[k].normal, want[k].normal);
        EXPECT_EQ(got[k].wall_velocity, want[k].wall_velocity);
      }
    }
}

// for_each_wall_contact acts once on each contact of find_wall_contacts, on 1, 2 and 3 threads,
// and sums the tallies: act records, per particle, the walls it was called
// for (each particle only by the thread acting on it).
TEST(WallScreens, ForEachContactActsOnceOnEachContact) {
  const auto ws = walls();
  const Particles<2> ps = cloud(3000, 7);
  const double t = 0.3, reach = 1.0;
  std::vector<cspm::WallContact<2>> list;
  cspm::find_wall_contacts(ps, ws, t, reach, list);
  std::vector<std::vector<int>> want(std::size_t(ps.n_owned));
  for (const auto& c : list) want[std::size_t(c.particle)].push_back(c.wall);
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    std::vector<std::vector<int>> got(std::size_t(ps.n_owned));
    const long count = cspm::for_each_wall_contact(ps, ws, t, reach, 5L,
                                                   [&](const cspm::WallContact<2>& c, long& n) {
                                                     got[std::size_t(c.particle)].push_back(c.wall);
                                                     ++n;
                                                   });
    EXPECT_EQ(count, 5 + long(list.size()));
    EXPECT_EQ(got, want);
  }
  omp_set_num_threads(saved);
}

// The probe's largest pressure within 2 dn_i of a wall's face is the exact rule's, wall by wall,
// with p_i growing with the distance, so that the largest is next to the threshold.
TEST(WallScreens, ProbeFindsTheLargestPressureNextToEachWall) {
  Particles<2> ps = cloud(3000, 9);
  const double t = 0.3;
  for (std::size_t k = 0; k < walls().size(); ++k) {
    auto ws = walls();
    const Wall<2>& w = ws[k];
    ws[k].probe = true;
    double want = 0;
    for (Index i = 0; i < ps.n_owned; ++i) {
      const Vec<2> y = ps.x.col(i);
      const double dn = cspm::local_spacing(ps, i), d = w.distance(y, t);
      const double away = w.two_sided ? std::abs(d) : d;
      ps.p[i] = 1 + away / dn;
      if (away < 2 * dn && w.covers(y, t, dn)) want = std::max(want, ps.p[i]);
    }
    WallPressureProbe probe(ws);
    probe.observe(ps, ws, t);
    const std::string csv = probe.csv();  // "t,p_max_wallK\n0.3,<p>\n"
    const double got = std::stod(csv.substr(csv.rfind(',') + 1));
    EXPECT_GT(want, 2.9) << w.name;  // a particle within 0.1 dn of the threshold
    EXPECT_EQ(got, want) << w.name;
  }
}

// The series holds one row per observation and one column per probed wall, in the walls'
// order: every wall but the second probed, two times, the pressures scaled between them.
TEST(WallScreens, ProbeSeriesHasARowPerStepAndAColumnPerProbedWall) {
  Particles<2> ps = cloud(3000, 9);
  auto ws = walls();
  ASSERT_GE(ws.size(), 3u);
  std::vector<std::size_t> probed;
  for (std::size_t k = 0; k < ws.size(); ++k)
    if (k != 1) {
      ws[k].probe = true;
      probed.push_back(k);
    }
  for (Index i = 0; i < ps.n_owned; ++i) ps.p[i] = 1 + 1e-3 * double(i);
  WallPressureProbe probe(ws);
  const double t[2] = {0.3, 0.35}, scale[2] = {1, 2};
  std::vector<std::vector<double>> want(2);
  for (int s = 0; s < 2; ++s) {
    ps.p *= scale[s];
    for (const std::size_t k : probed) {
      double best = 0;  // the exact rule, as in the test above
      for (Index i = 0; i < ps.n_owned; ++i) {
        const Vec<2> y = ps.x.col(i);
        const double dn = cspm::local_spacing(ps, i), d = ws[k].distance(y, t[s]);
        const double away = ws[k].two_sided ? std::abs(d) : d;
        if (away < 2 * dn && ws[k].covers(y, t[s], dn)) best = std::max(best, ps.p[i]);
      }
      want[std::size_t(s)].push_back(best);
    }
    probe.observe(ps, ws, t[s]);
  }
  std::istringstream csv(probe.csv());
  std::string line;
  std::getline(csv, line);
  std::string header = "t";
  for (const std::size_t k : probed) header += ",p_max_wall" + std::to_string(k);
  EXPECT_EQ(line, header);
  for (int s = 0; s < 2; ++s) {
    ASSERT_TRUE(std::getline(csv, line));
    std::istringstream row(line);
    std::string cell;
    std::getline(row, cell, ',');
    EXPECT_EQ(std::stod(cell), t[s]);
    for (std::size_t c = 0; c < probed.size(); ++c) {
      ASSERT_TRUE(std::getline(row, cell, ',')) << line;
      EXPECT_EQ(std::stod(cell), want[std::size_t(s)][c]) << "row " << s << " wall " << probed[c];
    }
    EXPECT_FALSE(std::getline(row, cell, ',')) << line;
  }
  EXPECT_FALSE(std::getline(csv, line));
  EXPECT_GT(want[1][0], 0);
}

// Every particle inside: no report. Then the lowest-indexed particle behind a wall or through
// the plate is reported, whichever wall it is, and nothing for a path past the plate's end, a
// particle exactly on a one-sided wall, or one that went round the plate's end within the step.
TEST(WallScreens, MonitorReportsTheFirstParticleThroughAWall) {
  const auto ws = walls();
  Particles<2> ps = cloud(2000, 7);
  for (Index i = 0; i < ps.n_owned; ++i) {      // all inside, away from every wall
    ps.x(0, i) = -0.9 + 0.05 * double(i % 20);  // columns x = -0.9 ... 0.05, off the plate
    ps.x(1, i) = -0.2 + 0.0004 * double(i);     // y in [-0.2, 0.6): below the top wall at t1
  }
  const cspm::StabilityMonitor<2> monitor(ps, 10);
  const Particles<2> before = ps;
  const double t0 = 0.45, t1 = 0.5;  // the top wall at y = 0.8
  EXPECT_FALSE(monitor.check(ps, before, ws, t0, t1));
  const auto report = [&](Particles<2>& moved) { return monitor.check(moved, before, ws, t0, t1); };
  {
    Particles<2> a = ps;
    a.x(0, 1500) = -1.0001;  // behind the left wall
    a.x(0, 1900) = -1.0;     // on it: not behind
    const auto r = report(a);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 1500);
    EXPECT_NE(r->reason.find("'left'"), std::string::npos) << r->reason;
  }
  {
    Particles<2> a = ps;
    a.x(1, 1200) = 0.85;  // above the top wall, which moved down to 0.8
    a.x(0, 1500) = -1.0001;
    const auto r = report(a);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 1200);
    EXPECT_NE(r->reason.find("'top'"), std::string::npos) << r->reason;
  }
  {
    Particles<2> a = ps;
    Particles<2> from = before;
    from.x.col(700) = Vec<2>(0.29, 0.1);  // through the plate, within its extent
    a.x.col(700) = Vec<2>(0.31, 0.1);
    from.x.col(300) = Vec<2>(0.29, 0.6);  // past its end
    a.x.col(300) = Vec<2>(0.31, 0.6);
    auto r = monitor.check(a, from, ws, t0, t1);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 700);
    EXPECT_NE(r->reason.find("'plate'"), std::string::npos) << r->reason;
    a.x.col(700) = from.x.col(700);
    EXPECT_FALSE(monitor.check(a, from, ws, t0, t1));
    // Sliding down the plate's face 2.3e-3 from it and 0.025 from its end (y = 0.4), then
    // round the end to 0.014 past it and 3.8e-3 behind the plate in one step of 0.05: the
    // chord cuts the plate 0.01 inside the end (the 2D finite wall's particle 1090 at CFL 1.6,
    // accuracy_tube.md). The way round the end is 0.0396 long: at 0.86 the particle covers
    // 0.043 within the step, so it went round; at 0.5 (0.025) it cannot have, and went through.
    from.x.col(800) = Vec<2>(0.2977, 0.375);
    from.v.col(800) = Vec<2>(0, 0.5);
    a.x.col(800) = Vec<2>(0.3038, 0.414);
    a.v.col(800) = Vec<2>(0.5, 0.7);
    EXPECT_TRUE(ws[2].crossed(from.x.col(800), t0, a.x.col(800), t1));
    EXPECT_FALSE(monitor.check(a, from, ws, t0, t1));
    a.v.col(800) = Vec<2>(0.3, 0.4);
    r = monitor.check(a, from, ws, t0, t1);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 800);
    EXPECT_NE(r->reason.find("'plate'"), std::string::npos) << r->reason;
    // A shallow path from within the plate's extent to past its end, the way round barely
    // longer than the chord, at any speed: it cuts the plate 0.075 inside its end, deeper than
    // h = 0.026, so it went through.
    from.x.col(800) = Vec<2>(0.29, 0.2);
    a.x.col(800) = Vec<2>(0.31, 0.45);
    a.v.col(800) = from.v.col(800) = Vec<2>(5, 5);
    r = monitor.check(a, from, ws, t0, t1);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 800);
    // Through the plate's middle to a point behind it within its extent (both ends within it:
    // no way round is considered), at the same speed: a crossing.
    a.x.col(800) = from.x.col(800);
    a.x.col(700) = Vec<2>(0.31, 0.1);
    from.v.col(700) = a.v.col(700) = Vec<2>(5, 5);
    r = monitor.check(a, from, ws, t0, t1);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->particle, 700);
  }
}

}  // namespace
