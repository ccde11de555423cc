// A run's state in a checkpoint (docs/user/outputs.md): named, typed binary records, written and
// read back by the same calls, so that doubles round-trip exactly and a plugin's `state` method
// describes its members once for both directions.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace cspm {

/// Writing (the default constructor) appends one record per call; reading (from the bytes of
/// one so written) checks each call's name, type and size against the next record and fills
/// the member: a mismatch throws InputError naming the checkpoint and the record. The calls
/// must come in the same order both ways, so a method is written as
///
///     void state(StateArchive& a) override { a.value("start", start_); a.value("rows", rows_); }
///
/// Supported: arithmetic values, std::string, fixed-size Eigen matrices of double (Vec, Mat),
/// contiguous containers of arithmetic values or of those matrices (std::vector), dynamic Eigen
/// vectors and matrices with fixed rows (Scalars, Points), std::map<std::string, double>, and
/// (each) std::vectors of structs.
class StateArchive {
 public:
  /// An empty archive to write into.
  StateArchive() = default;
  /// An archive to read back from `bytes`; `where` (the checkpoint file) starts every error.
  StateArchive(std::string bytes, std::string where);

  bool loading() const { return loading_; }
  /// The records written so far.
  const std::string& bytes() const { return bytes_; }
  /// Reading: whether every record has been read.
  bool at_end() const { return pos_ == bytes_.size(); }
  /// The checkpoint it is read from, for errors ("" when writing).
  const std::string& where() const { return where_; }

  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  void value(const std::string& name, T& v) {
    fixed(name, kind<T>(), sizeof(T), &v, 1);
  }
  template <int R, int C, int O, int MR, int MC>
  void value(const std::string& name, Eigen::Matrix<double, R, C, O, MR, MC>& m) {
    static_assert(R > 0 && C > 0, "a fixed-size matrix; dynamic ones: matrix()");
    fixed(name, 'f', sizeof(double), m.data(), std::size_t(R * C));
  }
  void value(const std::string& name, std::string& s);
  void value(const std::string& name, std::map<std::string, double>& m);
  /// A std::vector (or any contiguous container with resize) of arithmetic values or of
  /// fixed-size Eigen matrices of double.
  template <class T, class A>
  void value(const std::string& name, std::vector<T, A>& c) {
    using E = element<T>;
    const std::size_t per = sizeof(T) / sizeof(E);
    const std::size_t n = begin(name, kind<E>(), sizeof(E), c.size() * per);
    if (n % per) mismatch(name, "a multiple of " + std::to_string(per) + " values");
    if (loading_) c.resize(n / per);
    data(c.data(), n * sizeof(E));
  }
  /// A std::vector of structs: its size, then describe(element) for each (resized on load).
  template <class T, class A, class F>
  void each(const std::string& name, std::vector<T, A>& c, F&& describe) {
    std::size_t n = c.size();
    value(name, n);
    if (loading_) c.resize(n);
    for (T& e : c) describe(e);
  }
  /// A dynamic Eigen vector or a matrix with fixed rows (Scalars, Points, Ids), resized on load.
  template <class M>
  void matrix(const std::string& name, M& m) {
    using E = typename M::Scalar;
    constexpr int R = M::RowsAtCompileTime;
    const std::size_t n = begin(name, kind<E>(), sizeof(E), std::size_t(m.size()));
    if constexpr (R == Eigen::Dynamic) {
      if (loading_) m.resize(Eigen::Index(n));
    } else {
      if (n % std::size_t(R)) mismatch(name, "a multiple of " + std::to_string(R) + " values");
      if (loading_) m.resize(R, Eigen::Index(n / std::size_t(R)));
    }
    data(m.data(), n * sizeof(E));
  }

 private:
  template <class T, class = void>
  struct element_of {
    using type = T;
  };
  template <class T>
  struct element_of<T, std::void_t<typename T::Scalar>> {
    using type = typename T::Scalar;
  };
  template <class T>
  using element = typename element_of<T>::type;
  template <class T>
  static constexpr char kind() {
    static_assert(std::is_arithmetic_v<T>, "a value of arithmetic type");
    return std::is_floating_point_v<T> ? 'f' : std::is_signed_v<T> ? 'i' : 'u';
  }
  /// Writing: the header of a record of n elements of `type` and `size` bytes each, returning
  /// n; reading: checks the next record's header against name, type and size, returning its n.
  std::size_t begin(const std::string& name, char type, std::size_t size, std::size_t n);
  /// The record's payload of `bytes` bytes, from or into p.
  void data(void* p, std::size_t bytes);
  /// A record of exactly n elements at p.
  void fixed(const std::string& name, char type, std::size_t size, void* p, std::size_t n);
  [[noreturn]] void mismatch(const std::string& name, const std::string& expected) const;

  bool loading_ = false;
  std::string bytes_;
  std::size_t pos_ = 0;
  std::string where_;
};

}  // namespace cspm
