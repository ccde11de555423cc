// final.csv and summary.json of a run (see run_summary.hpp): conserved totals, the particle table
// and the JSON assembly.
#include "run_summary.hpp"

#include <unistd.h>

#include <cspm/version.hpp>
#include <cspm_internal/number_text.hpp>
#include <ctime>

namespace cspm {

using internal::OrderedJson;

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
  out += ",rho,p,u,h,m,id\n";
  out.reserve(out.size() + std::size_t(ps.n_owned) * (2 * Dim + 6) * 20);
  auto put = [&](double v) {
    append_number(out, v);
    out += ',';
  };
  for (Index i = 0; i < ps.n_owned; ++i) {
    for (int d = 0; d < Dim; ++d) put(ps.x(d, i));
    for (int d = 0; d < Dim; ++d) put(ps.v(d, i));
    put(ps.rho[i]);
    put(ps.p[i]);
    put(ps.u[i]);
    put(ps.h[i]);
    put(ps.m[i]);
    out += std::to_string(ps.id[i]);
    out += '\n';
  }
  return out;
}

namespace {

template <int Dim>
OrderedJson vec(const Vec<Dim>& v) {
  return std::vector<double>(v.data(), v.data() + Dim);
}

}  // namespace

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

OrderedJson run_json(const RunInfo& run) {
  OrderedJson j = OrderedJson::object();
  j["command"] = run.command;
  j["version"] = CSPM_VERSION;
  j["plugin_abi"] = CSPM_PLUGIN_ABI_VERSION;
  j["build"] = CSPM_BUILD_FLAVOUR;
  j["date"] = run.date;
  j["host"] = run.host;
  j["threads"] = run.threads;
  j["deck"] = run.deck;
  return j;
}

template <int Dim>
std::string summary_json(const SummaryInput<Dim>& in) {
  const RunResult& res = in.result;
  const Totals<Dim>& initial = in.initial;
  const Totals<Dim>& final_t = in.final_totals;
  OrderedJson j = OrderedJson::object();
  j["status"] = res.status;
  if (!res.message.empty()) j["message"] = res.message;
  j["cspm_version"] = CSPM_VERSION;
  j["deck"] = in.deck.path();
  j["dimension"] = Dim;
  j["particles"] = res.particles;
  j["t_end"] = in.settings.t_end;
  j["t_final"] = res.t_final;
  j["steps"] = res.steps;
  j["rate_evaluations"] = in.rate_evaluations;
  j["dt_min"] = in.dt_min;
  j["dt_max"] = in.dt_max;
  j["wall_seconds"] = res.wall_seconds;
  j["threads"] = in.run.threads;
  j["frames"] = in.frames;
  OrderedJson& plugins = j["plugins"] = OrderedJson::object();
  for (const auto& u : in.plugins)
    plugins[u.section] = {{"family", u.family}, {"name", u.name}, {"params", u.params}};
  OrderedJson& c = j["conservation"] = OrderedJson::object();
  c["mass"] = {{"initial", initial.mass},
               {"final", final_t.mass},
               {"relative_drift", (final_t.mass - initial.mass) / initial.mass}};
  c["momentum"] = {{"initial", vec<Dim>(initial.momentum)}, {"final", vec<Dim>(final_t.momentum)}};
  c["energy"] = {{"initial", initial.energy},
                 {"final", final_t.energy},
                 {"relative_drift", (final_t.energy - initial.energy) / initial.energy}};
  if (const Instability<Dim>* bad = in.instability)
    j["instability"] = {{"time", res.t_final},
                        {"step", res.steps + 1},
                        {"reason", bad->reason},
                        {"particle", long(bad->particle)},
                        {"position", vec<Dim>(bad->position)}};
  if (!in.walls.empty()) {
    OrderedJson& walls = j["walls"] = OrderedJson::array();
    for (const auto& w : in.walls) {
      Json entry = Json::object();
      entry.set("name", w.name);
      entry.set("point", Json(std::vector<double>(w.point.data(), w.point.data() + Dim)));
      entry.set("normal", Json(std::vector<double>(w.normal.data(), w.normal.data() + Dim)));
      entry.set("motion", w.motion_law);
      if (w.motion) w.motion->write(entry, res.output_dir);
      walls.push_back(internal::to_ordered_json(entry));
    }
  }
  if (in.add_parts) {
    // The postprocessors add to the whole summary through cspm::Json, their public type.
    Json whole = internal::from_ordered_json(j);
    in.add_parts(whole);
    j = internal::to_ordered_json(whole);
  }
  j["statistics"] = in.statistics;
  j["phase_seconds"] = in.phase_seconds;
  j["deck_values"] = in.deck.flat();
  j["run"] = run_json(in.run);
  return internal::json_text(j);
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
