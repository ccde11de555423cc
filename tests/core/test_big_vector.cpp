// Tests of BigVector and the huge-page helpers (big_vector.hpp): contents survive growth from
// std::allocator's blocks into mapped ones and back, Eigen resizes, and the mapped blocks get
// huge pages where the kernel offers them.
#include <gtest/gtest.h>

#include <cspm_internal/big_vector.hpp>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace cspm {
namespace {

TEST(BigVector, KeepsItsContentsAcrossTheMappingThreshold) {
  BigVector<std::int32_t> v;
  const std::size_t n = 3 * kHugeBytes / sizeof(std::int32_t);  // 12 MiB: mapped at the end
  for (std::size_t k = 0; k < n; ++k) v.push_back(std::int32_t(k * 7 % 1000003));
  for (std::size_t k = 0; k < n; k += 4099) ASSERT_EQ(v[k], std::int32_t(k * 7 % 1000003)) << k;
  EXPECT_EQ(v.back(), std::int32_t((n - 1) * 7 % 1000003));
  v.resize(100);  // a smaller size keeps the block; a copy of it uses std::allocator
  v.shrink_to_fit();
  for (std::size_t k = 0; k < 100; ++k) ASSERT_EQ(v[k], std::int32_t(k * 7 % 1000003));
  const BigVector<std::int32_t> w(n, -3);  // construct with a value fills the mapped block
  EXPECT_EQ(w.front(), -3);
  EXPECT_EQ(w[n / 2], -3);
  EXPECT_EQ(w.back(), -3);
}

TEST(BigVector, EigenResizeHelpers) {
  Points<2> x;
  zero_big(x, 2, 600000);  // 9.6 MB
  EXPECT_EQ(x.cols(), 600000);
  EXPECT_EQ(x.cwiseAbs().maxCoeff(), 0.0);
  x.col(12345) << 1.5, -2.5;
  resize_big(x, 2, 600000);  // the same size: nothing moves
  EXPECT_EQ(x(0, 12345), 1.5);
  EXPECT_EQ(x(1, 12345), -2.5);
  Scalars s;
  resize_big(s, 10, 1);
  EXPECT_EQ(s.size(), 10);
}

/// AnonHugePages (kB) of the mapping of /proc/self/smaps that contains p.
long huge_kb_of(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > line.find(' ')) {
      inside = lo <= a && a < hi;
    } else if (inside && line.rfind("AnonHugePages:", 0) == 0) {
      return std::stol(line.substr(14));
    }
  }
  return -1;
}

TEST(BigVector, MappedBlocksGetHugePagesWhereTheKernelOffersThem) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(mode, modes);
  if (modes.find("[never]") != std::string::npos || modes.empty())
    GTEST_SKIP() << "transparent huge pages are off here: " << modes;
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer builds map no block themselves (big_vector.hpp)";
#endif
  BigVector<double> v((std::size_t(16) << 20) / sizeof(double), 1.0);  // 16 MiB, all written
  EXPECT_GT(huge_kb_of(v.data()), 0) << "no huge page in the 16 MiB block (THP: " << modes << ")";
}

}  // namespace
}  // namespace cspm
