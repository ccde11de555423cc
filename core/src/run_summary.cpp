// final.csv and summary.json of a run (see run_summary.hpp): conserved totals, the particle table
// and the JSON assembly.
#include "run_summary.hpp"

#include <cspm/version.hpp>
#include <cspm_internal/number_text.hpp>

#include "json_writer.hpp"

namespace cspm {

template <int Dim>
Totals<Dim> totals(const Particles<Dim>& ps) {
  Totals<Dim> t;
  for (Index i = 0; i < ps.n_owned; ++i) {
    t.mass += ps.m[i];
    t.momentum += ps.m[i] * ps.v.col(i);
    t.energy += ps.m[i] * (ps.u[i] + 0.5 * ps.v.col(i).squaredNorm());
  }
  return t;
}

template <int Dim>
std::string csv_text(const Particles<Dim>& ps) {
  static const char* axes = "xyz";
  std::string out;
  for (int d = 0; d < Dim; ++d) out += std::string(d ? "," : "") + axes[d];
  for (int d = 0; d < Dim; ++d) out += std::string(",v") + axes[d];
  out += ",rho,p,u,h,m\n";
  out.reserve(out.size() + std::size_t(ps.n_owned) * (2 * Dim + 5) * 20);
  auto put = [&](double v, bool last = false) {
    append_number(out, v);
    out += last ? '\n' : ',';
  };
  for (Index i = 0; i < ps.n_owned; ++i) {
    for (int d = 0; d < Dim; ++d) put(ps.x(d, i));
    for (int d = 0; d < Dim; ++d) put(ps.v(d, i));
    put(ps.rho[i]);
    put(ps.p[i]);
    put(ps.u[i]);
    put(ps.h[i]);
    put(ps.m[i], true);
  }
  return out;
}

template <int Dim>
std::string summary_json(const SummaryInput<Dim>& in) {
  const RunResult& res = in.result;
  const Totals<Dim>& initial = in.initial;
  const Totals<Dim>& final_t = in.final_totals;
  JsonWriter j;
  j.begin_object();
  j.value("status", res.status);
  if (!res.message.empty()) j.value("message", res.message);
  j.value("cspm_version", CSPM_VERSION);
  j.value("deck", in.deck.path());
  j.value("dimension", Dim);
  j.value("particles", res.particles);
  j.value("t_end", in.settings.t_end);
  j.value("t_final", res.t_final);
  j.value("steps", res.steps);
  j.value("rate_evaluations", in.rate_evaluations);
  j.value("dt_min", in.dt_min);
  j.value("dt_max", in.dt_max);
  j.value("wall_seconds", res.wall_seconds);
  j.value("threads", in.threads);
  j.value("frames", in.frames);
  j.begin_object("plugins");
  for (const auto& u : in.plugins) {
    j.begin_object(u.section);
    j.value("family", u.family);
    j.value("name", u.name);
    j.object("params", u.params);
    j.end_object();
  }
  j.end_object();
  j.begin_object("conservation");
  j.begin_object("mass");
  j.value("initial", initial.mass).value("final", final_t.mass);
  j.value("relative_drift", (final_t.mass - initial.mass) / initial.mass);
  j.end_object();
  j.begin_object("momentum");
  j.value("initial", std::vector<double>(initial.momentum.data(), initial.momentum.data() + Dim));
  j.value("final", std::vector<double>(final_t.momentum.data(), final_t.momentum.data() + Dim));
  j.end_object();
  j.begin_object("energy");
  j.value("initial", initial.energy).value("final", final_t.energy);
  j.value("relative_drift", (final_t.energy - initial.energy) / initial.energy);
  j.end_object();
  j.end_object();
  if (const Instability<Dim>* bad = in.instability) {
    j.begin_object("instability");
    j.value("time", res.t_final);
    j.value("step", res.steps + 1);
    j.value("reason", bad->reason);
    j.value("particle", long(bad->particle));
    j.value("position", std::vector<double>(bad->position.data(), bad->position.data() + Dim));
    j.end_object();
  }
  if (!in.walls.empty()) {
    j.begin_array("walls");
    for (const auto& w : in.walls) {
      j.begin_object();
      j.value("name", w.name);
      j.value("point", std::vector<double>(w.point.data(), w.point.data() + Dim));
      j.value("normal", std::vector<double>(w.normal.data(), w.normal.data() + Dim));
      j.value("velocity", std::vector<double>(w.velocity.data(), w.velocity.data() + Dim));
      j.value("start_time", w.start_time);
      j.end_object();
    }
    j.end_array();
  }
  if (in.add_parts) in.add_parts(j.open());
  j.object("statistics", in.statistics);
  j.object("phase_seconds", in.phase_seconds);
  j.object("deck_values", in.deck.flat());
  j.end_object();
  return j.str();
}

template Totals<1> totals<1>(const Particles<1>&);
template Totals<2> totals<2>(const Particles<2>&);
template Totals<3> totals<3>(const Particles<3>&);
template std::string csv_text<1>(const Particles<1>&);
template std::string csv_text<2>(const Particles<2>&);
template std::string csv_text<3>(const Particles<3>&);
template std::string summary_json<1>(const SummaryInput<1>&);
template std::string summary_json<2>(const SummaryInput<2>&);
template std::string summary_json<3>(const SummaryInput<3>&);

}  // namespace cspm
