// Morris & Monaghan (1997) viscosity switch shared by the artificial-viscosity stabilizers
// (METHOD.md section 8.3): per-particle alpha_i, d alpha_i/dt = -(alpha_i - alpha_min)/tau_i + S_i.
#pragma once

#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/params.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/state.hpp>
#include <map>
#include <string>
#include <utility>

namespace cspm {

/// The switch of one viscosity plugin: its parameters, its field (`<plugin>_alpha`, a column of
/// the particles, so the mirror ghosts, the last good state and the frames carry it) and the
/// integration of alpha after each step.
///
/// d alpha_i/dt = -(alpha_i - alpha_min) / tau_i + S_i,  tau_i = h_i / (C c_i),
/// S_i = max(-div v_i, 0) (alpha_max - alpha_i)
/// (Morris & Monaghan 1997, the (alpha_max - alpha) factor of Rosswog et al. 2000). alpha_max is
/// the plugin's `alpha`; beta follows alpha: beta_ij = beta alpha_ij / alpha_max, so the ratio of
/// the deck's coefficients holds at every alpha.
///
/// How alpha is integrated (add_rates sees a const state, so the field cannot change there): each
/// add_rates records div v_i of its stage; after the step, alpha moves over dt with the equation's
/// coefficients frozen at the last stage's div v and the new h, c. Frozen, the equation is linear,
/// d alpha/dt = A - B alpha with B = 1/tau + S, A = alpha_min/tau + S alpha_max, and is solved
/// exactly: alpha <- alpha_inf + (alpha - alpha_inf) e^(-B dt), alpha_inf = A/B. That stays in
/// [alpha_min, alpha_max] for any dt (forward Euler would overshoot where dt |div v| > 1, i.e.
/// in a shock at CFL ~ 1). Within a step alpha is constant: the switch lags the flow by at most
/// one step, against tau ~ 10 h / c, i.e. tens of steps.
class ViscositySwitch {
 public:
  /// Adds the switch's keys to a viscosity's parameters.
  static void declare(ParamList& p) {
    p.string("switch", "none",
             "none: alpha and beta as given everywhere (the paper's Eq. 28); morris_monaghan: a "
             "per-particle alpha between alpha_min and alpha (METHOD.md section 8.3)")
        .choices({"none", "morris_monaghan"});
    p.real("alpha_min", 0.1, "With the switch: the floor alpha decays to away from shocks").min(0);
    p.real("decay", 0.1,
           "With the switch: C of the decay time tau = h / (C c) (Morris & Monaghan: 0.1-0.2)")
        .positive();
  }
  ViscositySwitch(const Params& p, std::string field)
      : on_(p.string("switch") == "morris_monaghan"),
        alpha_max_(p.real("alpha")),
        alpha_min_(std::min(p.real("alpha_min"), p.real("alpha"))),
        decay_(p.real("decay")),
        field_(std::move(field)) {}

  bool on() const { return on_; }
  const std::string& field() const { return field_; }

  /// Creates the field with alpha = alpha_max everywhere: the initial discontinuity steepens into
  /// a shock in the first steps, before the source could have raised a smaller alpha.
  template <int Dim>
  void initialize(Particles<Dim>& ps) const {
    if (on_) ps.require_field(field_).setConstant(alpha_max_);
  }

  /// alpha_i of every point (ghosts included: they copy their source's field), or nullptr when
  /// the field does not exist yet (a call before initialize, as a conformance test makes): then
  /// every particle has its initial alpha_max.
  template <int Dim>
  const double* alpha(const Particles<Dim>& ps) const {
    const auto it = ps.fields.find(field_);
    return it == ps.fields.end() || it->second.size() != ps.size() ? nullptr : it->second.data();
  }
  double alpha_max() const { return alpha_max_; }

  /// Keeps div v_i of the owned particles of this stage (the last stage's is used after the step).
  template <int Dim>
  void record(const Rates<Dim>& out, Index n) {
    if (div_v_.size() != n) div_v_.resize(n);
    for_each_range(
        n, [&](Index b, Index e) { div_v_.segment(b, e - b) = out.div_v.segment(b, e - b); });
    recorded_ = true;
  }

  /// Moves alpha over dt (see the class comment). Without a recorded div v for these particles
  /// (no rates since the last call) nothing happens: there is no source to integrate.
  template <int Dim>
  void advance(Particles<Dim>& ps, double dt) {
    const Index n = ps.n_owned;
    if (!recorded_ || div_v_.size() != n) return;
    if (!alpha(ps)) initialize(ps);  // rates before initialize (a test): alpha_max, as there
    Scalars& values = ps.fields.at(field_);
    const double *h = ps.h.data(), *c = ps.c.data(), *div = div_v_.data();
    double* a = values.data();
    const auto step = [&](Index b, Index e) {
      double sum = 0, top = 0;
      for (Index i = b; i < e; ++i) {
        const double inv_tau = decay_ * c[i] / h[i], s = std::max(-div[i], 0.0);
        const double rate = inv_tau + s;  // B
        const double target = (alpha_min_ * inv_tau + s * alpha_max_) / rate;
        a[i] = target + (a[i] - target) * std::exp(-rate * dt);
        sum += a[i];
        top = std::max(top, a[i]);
      }
      return std::pair{sum, top};
    };
    const auto [sum, top] = reduce(n, std::pair{0.0, 0.0}, step, [](auto x, auto y) {
      return std::pair{x.first + y.first, std::max(x.second, y.second)};
    });
    recorded_ = false;
    mean_ = n > 0 ? sum / double(n) : 0;
    max_ = top;
  }

  /// `<prefix>_switch_mean_alpha` and `_max_alpha` of the owned particles after the last step.
  void statistics(const std::string& prefix, std::map<std::string, double>& out) const {
    if (!on_) return;
    out[prefix + "_switch_mean_alpha"] = mean_;
    out[prefix + "_switch_max_alpha"] = max_;
  }

  /// What advance carries to the next step and to statistics (alpha itself is a particle field).
  void state(StateArchive& a) {
    a.matrix("switch.div_v", div_v_);
    a.value("switch.recorded", recorded_);
    a.value("switch.mean", mean_);
    a.value("switch.max", max_);
  }

 private:
  bool on_;
  double alpha_max_, alpha_min_, decay_;
  std::string field_;
  Scalars div_v_;
  bool recorded_ = false;
  double mean_ = 0, max_ = 0;
};

}  // namespace cspm
