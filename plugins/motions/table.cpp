// Motion law "table": velocity piecewise linear in time between the rows of a table (in the
// deck or a CSV file), the position its exact integral; at rest before the first row's time.
#include <algorithm>
#include <cspm/plugin.hpp>
#include <cspm/wall_motion.hpp>
#include <fstream>
#include <sstream>

#include "vectors.hpp"

namespace cspm {
namespace {

template <int Dim>
class Table : public WallMotion<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.reals("times", "", "The rows' times [s], non-decreasing (a time twice: a jump)");
    p.reals("velocities", "",
            "The rows' velocities [m/s], one number per dimension per row, row after row");
    p.string("file", "",
             "Instead of times and velocities: a CSV file of rows t, v_1 [, v_2, v_3] (a first "
             "line that is not numbers is a header)")
        .file();
    return p;
  }
  explicit Table(const Params& p) {
    const std::string& file = p.string("file");
    if (!file.empty()) {
      if (p.given("times") || p.given("velocities"))
        throw InputError("give either file or times and velocities, not both");
      read_csv(file);
    } else {
      times_ = p.reals("times");
      v_ = motion::vectors<Dim>(p.reals("velocities"), "velocities", times_.size());
    }
    if (times_.empty()) throw InputError("times: the table has no rows (give times or file)");
    for (std::size_t k = 1; k < times_.size(); ++k)
      if (!(times_[k] >= times_[k - 1]))
        throw InputError("times: row " + std::to_string(k + 1) + "'s time " +
                         motion::text(times_[k]) + " is before the row above's");
    // The shift at each row: the integral of the linear velocity, segment by segment.
    s_.assign(times_.size(), Vec<Dim>::Zero());
    for (std::size_t k = 1; k < times_.size(); ++k)
      s_[k] = s_[k - 1] + 0.5 * (times_[k] - times_[k - 1]) * (v_[k - 1] + v_[k]);
  }

  Vec<Dim> shift(double t) const override {
    if (t <= times_.front()) return Vec<Dim>::Zero();
    const std::size_t k = row(t);
    const double tau = t - times_[k];
    if (k + 1 == times_.size()) return s_[k] + tau * v_[k];
    const Vec<Dim> slope = (v_[k + 1] - v_[k]) / (times_[k + 1] - times_[k]);
    return s_[k] + tau * v_[k] + 0.5 * tau * tau * slope;
  }
  Vec<Dim> velocity(double t) const override {
    if (t < times_.front()) return Vec<Dim>::Zero();
    const std::size_t k = row(t);
    if (k + 1 == times_.size()) return v_[k];
    const double f = (t - times_[k]) / (times_[k + 1] - times_[k]);
    return v_[k] + f * (v_[k + 1] - v_[k]);
  }
  std::string describe() const override {
    return "table: " + std::to_string(times_.size()) +
           " rows from t = " + motion::text(times_.front()) + " s to " +
           motion::text(times_.back()) + " s, then " + motion::text<Dim>(v_.back()) + " m/s";
  }
  std::optional<UniformMotion<Dim>> uniform() const override {
    for (const auto& v : v_)
      if (v != v_.front()) return std::nullopt;
    return UniformMotion<Dim>{v_.front(), times_.front()};
  }

 private:
  /// The last row whose time is at most t (t >= the first time), past rows of equal times.
  std::size_t row(double t) const {
    return std::size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  }

  void read_csv(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw InputError("file: cannot read '" + file + "'");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream fields(line);
      std::vector<double> row;
      double x;
      while (fields >> x) row.push_back(x);
      const bool blank = line.find_first_not_of(" \t\r") == std::string::npos;
      if (blank || (n == 1 && row.empty())) continue;  // a header
      if (!fields.eof() || row.size() != std::size_t(Dim) + 1)
        throw InputError("file: " + file + ":" + std::to_string(n) + ": expected " +
                         std::to_string(Dim + 1) + " numbers (t and the velocity), got '" + line +
                         "'");
      times_.push_back(row[0]);
      v_.push_back(motion::vectors<Dim>({row.begin() + 1, row.end()}, "file", 1)[0]);
    }
  }

  std::vector<double> times_;
  std::vector<Vec<Dim>> v_, s_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(WallMotion, Table, "table",
                     "Velocity piecewise linear in time from a table (deck or CSV file)", 1, 2, 3);

}  // namespace cspm
