// Conservative corrected approximation (METHOD.md section 8.4, Eq. K1-K4): CSPM's corrected kernel
// gradients, antisymmetrized per pair, in the pairwise forms that conserve momentum and energy.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <vector>

namespace cspm {
namespace {

/// Per particle a corrected kernel gradient ghat_ij = A_i (g_ij - a_i) (g_ij = grad_i W_ij) with
/// sum_j V_j ghat_ij = 0 (a_i = sum_j V_j g_ij / sum_j V_j, when `zeroth`; else a_i = 0) and
/// sum_j V_j ghat_ij (x_j - x_i)^T = I (A_i the inverse of the first moment of g - a_i): exact
/// gradients of constant and linear fields as difference sums. Per pair the antisymmetric
/// G_ij = (ghat_ij - ghat_ji) / 2, and
///   grad p_i = sum_j V_j (p_i + p_j) G_ij,   grad v_i = sum_j V_j G_ij (v_j - v_i)^T,
/// so m_i Dv_i/Dt = -sum_j V_i V_j (p_i + p_j) G_ij is antisymmetric (momentum conserved) and
/// m_i Du_i/Dt = p_i V_i sum_j V_j v_ij . G_ij balances the work exactly (energy conserved).
template <int Dim>
class ConservativeCspm : public Approximation<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.boolean("zeroth", true,
              "Correct the zeroth moment too (sum_j V_j ghat_ij = 0), as a reproducing kernel's "
              "gradient: the pressure sum p_i + p_j then sees no constant part of p");
    p.real("min_rcond", 1e-3,
           "Reciprocal condition number of the moment matrix below which A_i = I (counted)")
        .min(0)
        .max(1);
    return p;
  }
  explicit ConservativeCspm(const Params& p)
      : zeroth_(p.boolean("zeroth")), max_cond_(1.0 / p.real("min_rcond")) {}

  void gradients(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out) override {
    const Index n = ps.n_owned, all = ps.size();
    volume_.resize(std::size_t(all));
    for_each_particle(all, [&](Index j) { volume_[std::size_t(j)] = ps.volume(j); });
    a_.resize(std::size_t(n));
    inv_.resize(std::size_t(n));
    // The corrections of every owned particle; how many fell back to A_i = I.
    const auto corrections = [&](Index b, Index e) {
      long fallbacks = 0;
      for (Index i = b; i < e; ++i) {
        Vec<Dim> sum_g = Vec<Dim>::Zero();
        double sum_v = 0;  // over the pairs, as the sums below (the self pair has G_ii = 0)
        for (const auto pair : nb.row(i)) {
          const double vol = volume_[std::size_t(pair.j())];
          sum_g += vol * pair.gradw();
          sum_v += vol;
        }
        const Vec<Dim> a = zeroth_ ? Vec<Dim>(sum_g / sum_v) : Vec<Dim>::Zero();
        Mat<Dim> m = Mat<Dim>::Zero();  // m(k, l) = sum_j V_j (g - a)_k (x_j - x_i)_l
        for (const auto pair : nb.row(i))
          m.noalias() -=
              volume_[std::size_t(pair.j())] * (pair.gradw() - a) * pair.dx().transpose();
        a_[std::size_t(i)] = a;
        if (!invert(m, inv_[std::size_t(i)])) {
          inv_[std::size_t(i)].setIdentity();
          ++fallbacks;
        }
      }
      return fallbacks;
    };
    const long fallbacks = reduce(n, 0L, corrections, [](long x, long y) { return x + y; });
    fallbacks_ += fallbacks;
    calls_ += 1;
    // The pair sums. A ghost (j >= n) has no correction of its own this evaluation: its pairs use
    // particle i's (G_ij = ghat_ij), the mirror image of i's being the nearest estimate of it.
    for_each_particle(n, [&](Index i) {
      const Mat<Dim>& ai = inv_[std::size_t(i)];
      const Vec<Dim>& shift_i = a_[std::size_t(i)];
      const double pi = ps.p[i];
      const Vec<Dim> vi = ps.v.col(i);
      Vec<Dim> gp = Vec<Dim>::Zero();
      Mat<Dim> gv = Mat<Dim>::Zero();
      for (const auto pair : nb.row(i)) {
        const Index j = pair.j();
        const Vec<Dim> g = pair.gradw();
        Vec<Dim> gij = ai * (g - shift_i);
        if (j < n) gij = 0.5 * (gij + inv_[std::size_t(j)] * (g + a_[std::size_t(j)]));
        const double vol = volume_[std::size_t(j)];
        gp += vol * (pi + ps.p[j]) * gij;
        gv.noalias() += vol * gij * (ps.v.col(j) - vi).transpose();
      }
      out.grad_p.col(i) = gp;
      out.grad_v[std::size_t(i)] = gv;
    });
  }

  std::map<std::string, double> statistics() const override {
    return {{"conservative_cspm_fallbacks_total", double(fallbacks_)},
            {"conservative_cspm_evaluations", double(calls_)}};
  }
  void state(StateArchive& a) override {
    a.value("fallbacks", fallbacks_);
    a.value("calls", calls_);
  }

 private:
  /// Inverse of M if its reciprocal condition number (infinity norm) is at least min_rcond.
  bool invert(const Mat<Dim>& m, Mat<Dim>& inv) const {
    const double det = m.determinant();
    if (!std::isfinite(det) || det == 0.0) return false;
    inv = m.inverse();
    const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
    const double inv_norm = inv.cwiseAbs().rowwise().sum().maxCoeff();
    return norm * inv_norm <= max_cond_;
  }

  bool zeroth_;
  double max_cond_;
  std::vector<double> volume_;
  std::vector<Vec<Dim>> a_;
  std::vector<Mat<Dim>> inv_;
  long fallbacks_ = 0, calls_ = 0;
};

}  // namespace

CSPM_REGISTER_PLUGIN(Approximation, ConservativeCspm, "conservative_cspm",
                     "CSPM's corrected kernel gradients antisymmetrized per pair: conserves "
                     "momentum and energy",
                     1, 2, 3);

}  // namespace cspm
