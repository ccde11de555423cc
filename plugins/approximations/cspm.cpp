// CSPM gradients (METHOD.md section 4, Eq. 24-27): (grad f)_i = M_i^-1 b_i with the correction
// matrix M_i solved in any dimension; an ill-conditioned M_i falls back to M_i = I (counted).
#include <Eigen/LU>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/parallel.hpp>
#include <cspm/plugin.hpp>
#include <vector>

namespace cspm {
namespace {

template <int Dim>
class Cspm : public Approximation<Dim> {
 public:
  explicit Cspm(const Params& p) : min_rcond_(p.real("min_rcond")) {}

  void gradients(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out) override {
    const Index n = ps.n_owned, all = ps.size();
    volume_.resize(std::size_t(all));
    long fallbacks = 0;
    parallel_region([&](int, int) {
#pragma omp for schedule(static)
      for (Index j = 0; j < all; ++j) volume_[std::size_t(j)] = ps.volume(j);
      long mine = 0;  // fallbacks of this thread's rows
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i) {
        // M(k, l) = sum_j (x_j - x_i)_l g_k V_j ; b = sum_j (f_j - f_i) g V_j  (dx = x_i - x_j)
        Mat<Dim> m = Mat<Dim>::Zero(), bv = Mat<Dim>::Zero();
        Vec<Dim> bp = Vec<Dim>::Zero();
        const double pi = ps.p[i];
        const Vec<Dim> vi = ps.v.col(i);
        for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e) {
          const Index j = nb.j[std::size_t(e)];
          const Vec<Dim> dx = nb.dx(i, e),
                         gv = dx * nb.dwdr_r[std::size_t(e)] * volume_[std::size_t(j)];
          m.noalias() -= gv * dx.transpose();
          bp += (ps.p[j] - pi) * gv;
          bv.noalias() += gv * (ps.v.col(j) - vi).transpose();
        }
        Mat<Dim> inv;
        if (invert(m, inv)) {
          out.grad_p.col(i) = inv * bp;
          out.grad_v[std::size_t(i)] = inv * bv;
        } else {
          ++mine;
          out.grad_p.col(i) = bp;
          out.grad_v[std::size_t(i)] = bv;
        }
      }
#pragma omp atomic
      fallbacks += mine;
    });
    fallbacks_ += fallbacks;
    max_fallbacks_ = std::max(max_fallbacks_, fallbacks);
    calls_ += 1;
  }

  std::map<std::string, double> statistics() const override {
    return {{"cspm_fallbacks_total", double(fallbacks_)},
            {"cspm_fallbacks_max_per_evaluation", double(max_fallbacks_)},
            {"cspm_evaluations", double(calls_)}};
  }

 private:
  /// Inverse of M if its reciprocal condition number (infinity norm) is at least min_rcond.
  bool invert(const Mat<Dim>& m, Mat<Dim>& inv) const {
    if constexpr (Dim == 1) {  // the same figures as below without Eigen's general path
      const double m00 = m(0, 0);
      if (!std::isfinite(m00) || m00 == 0.0) return false;
      inv(0, 0) = 1.0 / m00;
      return 1.0 / (std::abs(m00) * std::abs(inv(0, 0))) >= min_rcond_;
    }
    const double det = m.determinant();
    if (!std::isfinite(det) || det == 0.0) return false;
    inv = m.inverse();
    const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
    const double inv_norm = inv.cwiseAbs().rowwise().sum().maxCoeff();
    return 1.0 / (norm * inv_norm) >= min_rcond_;
  }

  double min_rcond_;
  std::vector<double> volume_;  // V_j = m_j / rho_j of all points, once per evaluation
  long fallbacks_ = 0, max_fallbacks_ = 0, calls_ = 0;
};

}  // namespace

void register_cspm(Registry& r) {
  ParamList p;
  p.real("min_rcond", 1e-3,
         "Reciprocal condition number of M_i below which the plain SPH gradient is used")
      .min(0)
      .max(1);
  register_plugin<Approximation, Cspm, 1, 2, 3>(
      r, "cspm", "Corrective SPM: first derivatives corrected by the moment matrix M_i^-1",
      std::move(p));
}

}  // namespace cspm
