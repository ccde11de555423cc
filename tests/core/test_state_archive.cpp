// StateArchive (cspm/state.hpp): what a checkpoint's records carry reads back bit for bit, and a
// record read under another name, type or size is an InputError naming the file and the record.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/particles.hpp>
#include <cspm/state.hpp>
#include <cspm/types.hpp>
#include <cstring>
#include <limits>

namespace cspm {
namespace {

// The same bits (NaN payloads and -0 included), which == cannot tell.
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(StateArchive, EveryKindReadsBackExactly) {
  double x = -0.0, denormal = std::numeric_limits<double>::denorm_min(), third = 1.0 / 3;
  double nan = std::numeric_limits<double>::quiet_NaN();
  long n = -7;
  bool flag = true;
  std::size_t count = 12;
  std::string text = "free_piston \xe2\x86\x92 wall";
  std::vector<double> list = {1e-300, 0.1, INFINITY};
  std::vector<Vec<2>> points = {Vec<2>(0.1, -0.2), Vec<2>(3, 4)};
  std::map<std::string, double> counters = {{"a", 1.5}, {"b", -2}};
  Points<2> xs = Points<2>::Random(2, 5);
  Scalars s = Scalars::Random(4);
  Ids ids = Ids::LinSpaced(3, 10, 12);
  Vec<3> v(1, 2, 3);
  struct Row {
    double t = 0;
    std::vector<double> rays;
    bool operator==(const Row& o) const { return t == o.t && rays == o.rays; }
  };
  std::vector<Row> rows = {{0.5, {1, 2}}, {0.75, {}}};
  const auto all = [&](StateArchive& a) {
    for (double* d : {&x, &denormal, &third, &nan}) a.value("real", *d);
    a.value("n", n);
    a.value("flag", flag);
    a.value("count", count);
    a.value("text", text);
    a.value("list", list);
    a.value("points", points);
    a.value("counters", counters);
    a.matrix("xs", xs);
    a.matrix("s", s);
    a.matrix("ids", ids);
    a.value("v", v);
    a.each("rows", rows, [&](Row& r) {
      a.value("row.t", r.t);
      a.value("row.rays", r.rays);
    });
  };
  StateArchive out;
  all(out);
  const auto expect =
      std::tuple{x,    denormal, third,    nan,           n,          flag,     count,     text,
                 list, points,   counters, Points<2>(xs), Scalars(s), Ids(ids), Vec<3>(v), rows};
  x = denormal = third = nan = 5;
  n = 0;
  flag = false;
  count = 0;
  text.clear();
  list.clear();
  points.clear();
  counters.clear();
  xs.resize(2, 0);
  s.resize(0);
  ids.resize(0);
  v.setZero();
  rows.clear();
  StateArchive in(out.bytes(), "ck");
  all(in);
  EXPECT_TRUE(in.at_end());
  EXPECT_TRUE(same_bits(x, std::get<0>(expect)));
  EXPECT_TRUE(same_bits(denormal, std::get<1>(expect)));
  EXPECT_TRUE(same_bits(third, std::get<2>(expect)));
  EXPECT_TRUE(same_bits(nan, std::get<3>(expect)));
  EXPECT_EQ(n, std::get<4>(expect));
  EXPECT_EQ(flag, std::get<5>(expect));
  EXPECT_EQ(count, std::get<6>(expect));
  EXPECT_EQ(text, std::get<7>(expect));
  EXPECT_EQ(list, std::get<8>(expect));
  EXPECT_EQ(points, std::get<9>(expect));
  EXPECT_EQ(counters, std::get<10>(expect));
  EXPECT_EQ(xs, std::get<11>(expect));
  EXPECT_EQ(s, std::get<12>(expect));
  EXPECT_EQ(ids, std::get<13>(expect));
  EXPECT_EQ(v, std::get<14>(expect));
  EXPECT_EQ(rows, std::get<15>(expect));
}

// The message of the InputError that reading `read` from an archive of `written` throws.
template <class W, class R>
std::string mismatch(W written, R read) {
  StateArchive out;
  written(out);
  StateArchive in(out.bytes(), "run/checkpoint.cspm");
  try {
    read(in);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StateArchive, AMismatchNamesTheFileAndTheRecord) {
  double d = 1;
  long l = 1;
  std::vector<double> list(3, 1.0);
  Vec<2> v2 = Vec<2>::Zero();
  Vec<3> v3 = Vec<3>::Zero();
  EXPECT_EQ(mismatch([&](StateArchive& a) { a.value("start", d); },
                     [&](StateArchive& a) { a.value("work", d); }),
            "run/checkpoint.cspm: expected the state 'work' but the checkpoint has 'start' "
            "there: it was written by a run with other plugins or another build");
  EXPECT_NE(mismatch([&](StateArchive& a) { a.value("calls", d); },
                     [&](StateArchive& a) { a.value("calls", l); })
                .find("the state 'calls' does not fit: expected 64-bit integers (the "
                      "checkpoint has 64-bit reals)"),
            std::string::npos);
  EXPECT_NE(mismatch([&](StateArchive& a) { a.value("segment.a", v2); },
                     [&](StateArchive& a) { a.value("segment.a", v3); })
                .find("expected 3 value(s) (the checkpoint has 2)"),
            std::string::npos);
  // Cut short: every prefix of a record is a clear error, never a read past the end.
  StateArchive out;
  out.value("times", list);
  for (std::size_t k = 0; k < out.bytes().size(); ++k) {
    StateArchive in(out.bytes().substr(0, k), "ck");
    EXPECT_THROW(in.value("times", list), InputError) << k << " bytes";
  }
}

}  // namespace
}  // namespace cspm
