// The probes postprocessor: a uniform field sampled exactly, a linear one closely, no value where
// no particle reaches; lines, the sampling times, the parameters' errors; and in a run, probes.csv
// at the frames' times, its last row the Shepard average of final.csv, close to the exact tube.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/eos.hpp>
#include <cspm/errors.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/kernel.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm_internal/json_text.hpp>
#include <fstream>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

/// The rows of a CSV file of numbers (the header in `header`).
std::vector<std::vector<double>> read_rows(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

/// A probes postprocessor with `params` run over states: initialize with `ps` at t = 0, then
/// observe(ps, t_k, output_time_k) for each step, finish at `t_final`; returns probes.csv's rows.
template <int Dim>
struct Harness {
  Particles<Dim> ps;
  std::vector<Wall<Dim>> walls;
  SceneSetup<Dim> scene;
  std::unique_ptr<EquationOfState<Dim>> eos = test::make<EquationOfState, Dim>("ideal_gas");
  std::unique_ptr<Kernel<Dim>> kernel = test::make<Kernel, Dim>("cubic_spline");
  std::vector<double> output_times{1.0}, window;
  std::string dir;
  std::unique_ptr<Postprocessor<Dim>> pp;
  std::string header;
  Json summary = Json::object();

  Harness(Particles<Dim> particles, const std::string& params, const std::string& name)
      : ps(std::move(particles)), dir(test::scratch_dir(name)) {
    pp = test::make<Postprocessor, Dim>("probes", params);
    const PostprocessContext<Dim> ctx{ps,           walls,  scene, *eos,   1.0,
                                      output_times, window, dir,   *kernel};
    pp->initialize(ctx);
  }

  std::vector<std::vector<double>> rows() {
    pp->write(summary, dir);
    return read_rows(dir + "/probes.csv", &header);
  }
};

/// A 2D lattice of 41 x 41 particles on [0, 1]^2 (dx = 0.025), h = 1.3 dx, rho = 1 and m = dx^2
/// (volumes dx^2), p, u, c and both velocity components set by f.
Particles<2> lattice_with(double (*f)(const Vec<2>&), double jitter = 0) {
  Particles<2> ps = test::lattice<2>(41, 0.025, 1.3, jitter);
  for (Index i = 0; i < ps.n_owned; ++i) {
    const double v = f(ps.x.col(i));
    ps.p[i] = ps.u[i] = ps.c[i] = v;
    ps.v.col(i).setConstant(v);
  }
  return ps;
}

TEST(Probes, UniformFieldIsExactAndAPointOutOfReachHasNoValue) {
  // Near a corner too (a third of the support missing): Shepard's normalisation makes a constant
  // exact wherever any particle reaches. Exact up to the rounding of ~30 terms: 1e-14.
  Harness<2> h(lattice_with([](const Vec<2>&) { return 2.5; }),
               "points = 0.5,0.5 0.1234,0.4567 0,0 3,3\nfields = p rho vx vy", "probes_uniform");
  const auto rows = h.rows();
  ASSERT_EQ(rows.size(), 1u);  // t = 0 only: no step was observed
  EXPECT_EQ(h.header,
            "t,p_0,rho_0,vx_0,vy_0,p_1,rho_1,vx_1,vy_1,p_2,rho_2,vx_2,vy_2,p_3,rho_3,"
            "vx_3,vy_3");
  ASSERT_EQ(rows[0].size(), 17u);
  EXPECT_EQ(rows[0][0], 0.0);
  for (int k = 1; k <= 12; ++k)  // p rho vx vy of the 3 points reached; rho is 1
    EXPECT_NEAR(rows[0][std::size_t(k)], k % 4 == 2 ? 1.0 : 2.5, 1e-14) << k;
  for (int k = 13; k <= 16; ++k) EXPECT_TRUE(std::isnan(rows[0][std::size_t(k)])) << k;
  // summary.json: the points, the fields, the file.
  const Json* s = h.summary.find("probes");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->find("file")->string(), "probes.csv");
  EXPECT_EQ(s->find("points")->items().size(), 4u);
  EXPECT_EQ(s->find("samples")->integer(), 1);
  EXPECT_TRUE(s->find("interval")->is_null());
}

TEST(Probes, LinearFieldIsCloseInside) {
  // f = 1 + 3x - 2y (|grad f| = 3.6). Inside (the support whole) the only error is the lattice's
  // discrete first moment of W, sum (x_j - y) V_j W_j / sum V_j W_j, which vanishes on lattice
  // points and midpoints by symmetry and is a small fraction of dx elsewhere: measured at most
  // 1.6e-3 |grad f| dx at these points, bound 5e-3 |grad f| dx (3x). Jittered by 0.2 dx the
  // moment is first order in the jitter: measured 0.063 |grad f| dx, bound 0.2 |grad f| dx (3x).
  // A sample that took the wrong particles or h would be off by a good part of dx |grad f|.
  const auto f = [](const Vec<2>& x) { return 1 + 3 * x[0] - 2 * x[1]; };
  const std::vector<Vec<2>> pts = {{0.5, 0.5}, {0.3125, 0.61}, {0.2345, 0.7777}, {0.77, 0.2}};
  std::string points;
  for (const auto& y : pts) points += std::to_string(y[0]) + "," + std::to_string(y[1]) + " ";
  const double grad = std::sqrt(13.0), dx = 0.025;
  for (const auto& [jitter, bound] : {std::pair{0.0, 5e-3}, {0.2, 0.2}}) {
    SCOPED_TRACE(jitter);
    Harness<2> h(lattice_with(f, jitter), "points = " + points, "probes_linear");
    const auto rows = h.rows();
    ASSERT_EQ(rows.size(), 1u);
    double worst = 0;
    for (std::size_t k = 0; k < pts.size(); ++k)
      worst = std::max(worst, std::abs(rows[0][k + 1] - f(pts[k])) / (grad * dx));
    std::printf("probes, linear field, jitter %.1f dx: worst error %.3g |grad f| dx\n", jitter,
                worst);
    EXPECT_LT(worst, bound);
  }
}

TEST(Probes, LinesAndSamplingTimes) {
  // A line of 5 points; with interval 0.1 and steps of 0.03: t = 0, then the first step at or
  // after 0.1, 0.2, 0.3, and the final state (0.33 is not a multiple).
  const auto ps = lattice_with([](const Vec<2>& x) { return x[0]; });
  Harness<2> h(ps, "lines = 0.1,0.5 0.9,0.5 5\nfields = p\ninterval = 0.1", "probes_times");
  for (int k = 1; k <= 11; ++k) h.pp->observe(h.ps, h.walls, 0.03 * k, 0.03, false);
  h.pp->finish(h.ps, h.walls, 0.33);
  const auto rows = h.rows();
  std::vector<double> times;
  for (const auto& r : rows) times.push_back(r[0]);
  ASSERT_EQ(times.size(), 5u);
  EXPECT_EQ(times[0], 0.0);
  EXPECT_NEAR(times[1], 0.12, 1e-15);
  EXPECT_NEAR(times[2], 0.21, 1e-15);
  EXPECT_NEAR(times[3], 0.30, 1e-15);
  EXPECT_NEAR(times[4], 0.33, 1e-15);
  ASSERT_EQ(rows[0].size(), 6u);
  for (int k = 0; k < 5; ++k)  // f = x on the line's points 0.1 .. 0.9, lattice points: exact by
    EXPECT_NEAR(rows[0][std::size_t(k) + 1], 0.1 + 0.2 * k, 1e-13) << k;  // symmetry, to rounding

  // Without an interval: t = 0 and the steps that end on an output time.
  Harness<2> out(ps, "points = 0.5,0.5", "probes_output_times");
  out.pp->observe(out.ps, out.walls, 0.5, 0.5, false);
  out.pp->observe(out.ps, out.walls, 1.0, 0.5, true);
  out.pp->finish(out.ps, out.walls, 1.0);
  const auto at_outputs = out.rows();
  ASSERT_EQ(at_outputs.size(), 2u);
  EXPECT_EQ(at_outputs[1][0], 1.0);
  // interval = 0: after every step.
  Harness<2> every(ps, "points = 0.5,0.5\ninterval = 0", "probes_every_step");
  for (int k = 1; k <= 3; ++k) every.pp->observe(every.ps, every.walls, 0.01 * k, 0.01, false);
  EXPECT_EQ(every.rows().size(), 4u);
}

TEST(Probes, BadPointsLinesAndFieldsAreInputErrors) {
  const auto message = [](const std::string& params) -> std::string {
    try {
      (void)test::make<Postprocessor, 2>("probes", params);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("points = 0.1,0.2 0.3").find("'0.3' has 1 coordinate(s); a point in 2D has 2"),
            std::string::npos);
  EXPECT_NE(message("points = 0.1,zz").find("'zz' in '0.1,zz' is not a finite real number"),
            std::string::npos);
  EXPECT_NE(message("lines = 0,0 1,0").find("is not a list of 'start end N' triples"),
            std::string::npos);
  EXPECT_NE(message("lines = 0,0 1,0 1").find("'1' of line 1 is not an integer in [2, 100000]"),
            std::string::npos);
  EXPECT_NE(message("lines = 0,0 1,0 100000000000").find("is not an integer in [2, 100000]"),
            std::string::npos);
  EXPECT_NE(message("fields = p vz").find("'vz' needs a dimension above 2"), std::string::npos);
}

// In a run: the 1D tube with a probe in the left state, two in the star region and a line.
TEST(Probes, InARunAtTheFramesTimesAndCloseToTheExactSolution) {
  const std::string dir = test::scratch_dir("probes_run");
  std::string out;
  ASSERT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR +
                                  "/share/decks/shock_tube_1d.ini -o " + dir +
                                  " --no-progress -q --set output.frames=false"
                                  " --set postprocessors.list=probes"
                                  " --set 'postprocessor.probes.points=-0.45 0.08 0.24'"
                                  " --set 'postprocessor.probes.lines=-0.3 0.3 7'"
                                  " --set 'postprocessor.probes.fields=p rho'",
                              &out),
            0)
      << out;
  std::string header;
  const auto rows = read_rows(dir + "/probes.csv", &header);
  EXPECT_EQ(header.substr(0, 28), "t,p_0,rho_0,p_1,rho_1,p_2,rh");
  ASSERT_EQ(rows.size(), 5u);  // t = 0 and the output times 0.05 0.1 0.15 0.2
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(rows[k][0], 0.05 * double(k), 1e-12);
  ASSERT_EQ(rows[0].size(), 1u + 2 * 10);
  // t = 0 at x = -0.45: the undisturbed left state, p = rho = 1, uniform around it (exact to
  // rounding: 1e-13).
  EXPECT_NEAR(rows[0][1], 1.0, 1e-13);
  EXPECT_NEAR(rows[0][2], 1.0, 1e-13);

  // The last row is the Shepard average of final.csv's particles (the run's kernel, cubic
  // spline, and h), recomputed here: the same sums, in another order (1e-12 relative).
  const auto kernel = test::make<Kernel, 1>("cubic_spline");
  std::string csv_header;
  const auto particles = read_rows(dir + "/final.csv", &csv_header);
  ASSERT_EQ(csv_header, "x,vx,rho,p,u,h,m,id");
  const auto shepard = [&](double y, int col) {
    double num = 0, den = 0;
    for (const auto& r : particles) {
      const double w = kernel->w(std::abs(y - r[0]), r[5]) * r[6] / r[2];
      num += w * r[std::size_t(col)];
      den += w;
    }
    return num / den;
  };
  const std::vector<double> ys = {-0.45, 0.08, 0.24, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3};
  for (std::size_t k = 0; k < ys.size(); ++k) {
    EXPECT_NEAR(rows[4][1 + 2 * k], shepard(ys[k], 3), 1e-12 * shepard(ys[k], 3)) << ys[k];
    EXPECT_NEAR(rows[4][2 + 2 * k], shepard(ys[k], 2), 1e-12 * shepard(ys[k], 2)) << ys[k];
  }
  // Against the exact solution at t = 0.2, in the star region: p* = 0.4293 either side of the
  // contact (at x = 0.135), rho = 0.5467 at x = 0.08 and 0.4573 at x = 0.24 (4 spacings from the
  // contact and the shock, at 0.297). Measured within 0.5 %; bound 2 % (the smeared waves' tails
  // still reach these points on a 400-particle tube).
  const exact::RiemannSolver solver({1, 0, 1}, {0.25, 0, 0.1795}, 1.4);
  for (std::size_t k : {1u, 2u}) {
    const exact::GasState e = solver.sample(ys[k] / 0.2);
    EXPECT_NEAR(rows[4][1 + 2 * k], e.p, 0.02 * e.p) << ys[k];
    EXPECT_NEAR(rows[4][2 + 2 * k], e.rho, 0.02 * e.rho) << ys[k];
  }
  // summary.json: the points in order, lines last.
  const auto s = internal::read_json_file(dir + "/summary.json");
  ASSERT_TRUE(s.contains("probes"));
  EXPECT_EQ(s.at("probes").at("points").size(), 10u);
  EXPECT_EQ(s.at("probes").at("points")[3], std::vector<double>{-0.3});
  EXPECT_EQ(s.at("probes").at("samples"), 5);
}

}  // namespace
}  // namespace cspm
