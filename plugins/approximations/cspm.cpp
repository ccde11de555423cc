// CSPM gradients (METHOD.md section 4, Eq. 24-27): (grad f)_i = M_i^-1 b_i with the correction
// matrix M_i solved in any dimension; an ill-conditioned M_i falls back to M_i = I (counted).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <vector>

namespace cspm {
namespace {

template <int Dim>
class Cspm : public Approximation<Dim> {
  using V8 = double __attribute__((vector_size(64)));
  using V4 = double __attribute__((vector_size(32)));

 public:
  static ParamList params() {
    ParamList p;
    p.real("min_rcond", 1e-3,
           "Reciprocal condition number of M_i below which the plain SPH gradient is used")
        .min(0)
        .max(1);
    return p;
  }
  explicit Cspm(const Params& p) : max_cond_(1.0 / p.real("min_rcond")) {}

  void gradients(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out) override {
#ifdef __AVX__  // with SSE2 alone the 8-wide vectors take 4 instructions each: no gain
    if constexpr (Dim == 1) {
      gradients_1d(ps, nb, out);
      return;
    }
    if constexpr (Dim == 2) {
      gradients_2d(ps, nb, out);
      return;
    }
#endif
    volume_.resize(std::size_t(ps.size()));
    solve_rows(
        ps, out,
        [&](Index b, Index e) {
          with_volumes(ps, b, e, [&](Index j, double vol) { volume_[std::size_t(j)] = vol; });
        },
        [&](Index i, Mat<Dim>& m, Vec<Dim>& bp, Mat<Dim>& bv) {
          // M(k, l) = sum_j (x_j - x_i)_l g_k V_j ; b = sum_j (f_j - f_i) g V_j  (dx = x_i - x_j)
          m.setZero();
          bv.setZero();
          bp.setZero();
          const double pi = ps.p[i];
          const Vec<Dim> vi = ps.v.col(i);
          for (const auto pair : nb.row(i)) {
            const Index j = pair.j();
            const Vec<Dim> dx = pair.dx(), gv = dx * pair.dwdr_r() * volume_[std::size_t(j)];
            m.noalias() -= gv * dx.transpose();
            bp += (ps.p[j] - pi) * gv;
            bv.noalias() += gv * (ps.v.col(j) - vi).transpose();
          }
        });
  }

  /// The same sums in 1D with one 4-wide vector per entry: per point a 32-byte record
  /// P = (x, v, p, V), d = P_j - P_i, and gv d_0, gv d_1, gv d_2 are M, b_v and b_p (as in
  /// gradients_2d: the same operations in the same order as the general path). The tube's rows
  /// hold about 4 entries, so the general path's per-entry loads were most of its time.
  void gradients_1d(const Particles<1>& ps, const Neighbours<1>& nb, Rates<1>& out) {
    const auto pack = packer(ps, records4_, [&](Index j, double vol) {
      return V4{ps.x(0, j), ps.v(0, j), ps.p[j], vol};
    });
    const V4* rec = records4_.data();
    solve_rows(ps, out, pack, [&](Index i, Mat<1>& m, Vec<1>& bp, Mat<1>& bv) {
      const V4 pi = rec[i];
      V4 acc = {};
      for (const auto pair : nb.row(i)) {
        const V4 pj = rec[pair.j()];
        const V4 d = pj - pi;
        const double gv = -d[0] * pair.dwdr_r() * pj[3];
        acc += gv * d;
      }
      m(0, 0) = acc[0];
      bv(0, 0) = acc[1];
      bp(0) = acc[2];
    });
  }

  /// The same sums in 2D with one 8-wide vector per entry. Per point a 64-byte record
  /// P = (x, v, p, V, 0, 0), so d = P_j - P_i holds x_j - x_i, v_j - v_i and p_j - p_i at once;
  /// with gv = (x_i - x_j) dW/dr / r V_j, the products gv_k d_l (l < 4) are the entries of M
  /// and b_v, gv_k d_4 those of b_p. The same operations in the same order as the general
  /// path (x_j - x_i = -(x_i - x_j) exactly), so the same figures, at half of the instructions
  /// (17 per entry with AVX-512).
  void gradients_2d(const Particles<2>& ps, const Neighbours<2>& nb, Rates<2>& out) {
    const auto pack = packer(ps, records_, [&](Index j, double vol) {
      return V8{ps.x(0, j), ps.x(1, j), ps.v(0, j), ps.v(1, j), ps.p[j], vol, 0, 0};
    });
    const V8* rec = records_.data();
    solve_rows(ps, out, pack, [&](Index i, Mat<2>& m, Vec<2>& bp, Mat<2>& bv) {
      const V8 pi = rec[i];
      V8 acc = {}, accp = {};  // (gv_0 d_0..3, gv_1 d_0..3); gv_0 d_4 in lane 0, gv_1 d_4 in 4
      for (const auto pair : nb.row(i)) {
        const V8 pj = rec[pair.j()];
        const V8 d = pj - pi;
        const V8 dx = -__builtin_shufflevector(d, d, 0, 0, 0, 0, 1, 1, 1, 1);
        const V8 vol = __builtin_shufflevector(pj, pj, 5, 5, 5, 5, 5, 5, 5, 5);
        const V8 gv = dx * pair.dwdr_r() * vol;
        acc += gv * __builtin_shufflevector(d, d, 0, 1, 2, 3, 0, 1, 2, 3);
        accp += gv * __builtin_shufflevector(d, d, 4, 4, 4, 4, 4, 4, 4, 4);
      }
      m << acc[0], acc[1], acc[4], acc[5];
      bv << acc[2], acc[3], acc[6], acc[7];
      bp << accp[0], accp[4];
    });
  }

  /// put(j, V_j) for every point j in [b, e), V_j = m_j / rho_j: the divisions of a block in a
  /// loop of their own, which vectorises (one per point between the stores of a record, they
  /// were a fifth of the 1D gradients).
  template <class Put>
  static void with_volumes(const Particles<Dim>& ps, Index b, Index e, Put&& put) {
    constexpr Index kBlock = 256;
    double vol[kBlock];
    const double *m = ps.m.data(), *rho = ps.rho.data();
    for (Index j0 = b; j0 < e; j0 += kBlock) {
      const Index len = std::min(kBlock, e - j0);
      for (Index k = 0; k < len; ++k) vol[k] = m[j0 + k] / rho[j0 + k];
      for (Index k = 0; k < len; ++k) put(j0 + k, vol[k]);
    }
  }

  /// The pack(b, e) of solve_rows for a record path: sizes `store` to every point, then
  /// store[j] = make(j, V_j) for the points [b, e).
  template <class V, class Make>
  static auto packer(const Particles<Dim>& ps, std::vector<V>& store, Make make) {
    if (store.size() < std::size_t(ps.size())) store.resize(std::size_t(ps.size()));
    return [&ps, rec = store.data(), make](Index b, Index e) {
      with_volumes(ps, b, e, [&](Index j, double vol) { rec[j] = make(j, vol); });
    };
  }

  /// What the paths share: pack(b, e) over ranges of all the points, then for every owned row i its
  /// sums (M_i, b_p, b_v) and grad p_i = M_i^-1 b_p, grad v_i = M_i^-1 b_v, or the sums themselves
  /// where M_i is ill-conditioned (a fallback, counted).
  template <class Pack, class Sums>
  void solve_rows(const Particles<Dim>& ps, Rates<Dim>& out, Pack&& pack, Sums&& sums) {
    const Index n = ps.n_owned, all = ps.size();
    for_each_range(all, pack);
    // The rows; how many fell back (an integer sum: the same in any order).
    const auto rows = [&](Index b, Index e) {
      long fallbacks = 0;
      for (Index i = b; i < e; ++i) {
        Mat<Dim> m, bv, inv;
        Vec<Dim> bp;
        sums(i, m, bp, bv);
        if (invert(m, inv)) {
          out.grad_p.col(i) = inv * bp;
          out.grad_v[std::size_t(i)] = inv * bv;
        } else {
          ++fallbacks;
          out.grad_p.col(i) = bp;
          out.grad_v[std::size_t(i)] = bv;
        }
      }
      return fallbacks;
    };
    const long fallbacks = reduce(n, 0L, rows, [](long a, long b) { return a + b; });
    fallbacks_ += fallbacks;
    max_fallbacks_ = std::max(max_fallbacks_, fallbacks);
    calls_ += 1;
  }

  std::map<std::string, double> statistics() const override {
    return {{"cspm_fallbacks_total", double(fallbacks_)},
            {"cspm_fallbacks_max_per_evaluation", double(max_fallbacks_)},
            {"cspm_evaluations", double(calls_)}};
  }
  void state(StateArchive& a) override {
    a.value("fallbacks", fallbacks_);
    a.value("max_fallbacks", max_fallbacks_);
    a.value("calls", calls_);
  }

 private:
  /// Inverse of M if its reciprocal condition number (infinity norm) is at least min_rcond:
  /// cond = |M| |M^-1| at most 1 / min_rcond (a product, not a division per row).
  bool invert(const Mat<Dim>& m, Mat<Dim>& inv) const {
    if constexpr (Dim == 1) {  // the same figures as below without Eigen's general path
      const double m00 = m(0, 0);
      if (!std::isfinite(m00) || m00 == 0.0) return false;
      inv(0, 0) = 1.0 / m00;
      return std::abs(m00) * std::abs(inv(0, 0)) <= max_cond_;
    }
    const double det = m.determinant();
    if (!std::isfinite(det) || det == 0.0) return false;
    inv = m.inverse();
    const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
    const double inv_norm = inv.cwiseAbs().rowwise().sum().maxCoeff();
    return norm * inv_norm <= max_cond_;
  }

  double max_cond_;             // 1 / min_rcond (infinite for 0)
  std::vector<double> volume_;  // V_j = m_j / rho_j of all points, once per evaluation
  std::vector<V8> records_;     // 2D: (x, v, p, V, 0, 0)
  std::vector<V4> records4_;    // 1D: (x, v, p, V)
  long fallbacks_ = 0, max_fallbacks_ = 0, calls_ = 0;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Approximation, Cspm, "cspm",
                     "Corrective SPM: first derivatives corrected by the moment matrix M_i^-1", 1,
                     2, 3);

}  // namespace cspm
