// study.csv from the cases' summary.json files (Boost.PropertyTree JSON reader): errors against
// the exact solution (mean |f - f_exact| in the window), p2/p1, radial probe, instability.
#include "study_table.hpp"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace pt = boost::property_tree;

namespace cspm::study {

namespace {

const pt::ptree* child(const pt::ptree& t, const std::string& key) {
  const auto it = t.find(key);
  return it == t.not_found() ? nullptr : &it->second;
}

/// The number in `text`; NaN when there is none (empty, or null: a probe that found nothing).
double real(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return text.empty() || *end != '\0' ? std::nan("") : v;
}

/// A number re-printed with 6 significant digits ("" when there is none).
std::string num(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
std::string num(const std::string& text, const char* format = "%.6g") {
  return num(real(text), format);
}

std::string value(const pt::ptree& t, const std::string& key) {
  const auto* c = child(t, key);
  return c ? c->data() : "";
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

void read_probes(const pt::ptree& s, Row& r) {
  if (const auto* ex = child(s, "exact_riemann"); ex && value(*ex, "valid") == "true")
    if (const auto* e = child(*ex, "mean_abs_error"))
      for (const char* f : {"rho", "v", "p", "u"}) r[std::string("l1_") + f] = num(value(*e, f));
  if (const auto* rp = child(s, "reflection_probe")) {
    r["p1"] = num(value(*rp, "p1_measured"));
    r["p2"] = num(value(*rp, "p2_measured"));
    if (value(*rp, "valid") == "true" && value(*rp, "reflected_shock_exists") == "true") {
      r["p2_p1"] = num(value(*rp, "p2_over_p1_measured"));
      r["p2_p1_exact"] = num(value(*rp, "p2_over_p1_exact"));
    }
  }
  if (const auto* rad = child(s, "radial_probe"))
    if (const auto* times = child(*rad, "times"); times && !times->empty()) {
      const pt::ptree& last = times->back().second;
      const double ref = real(value(last, "shock_radius_reference"));
      double worst = 0;  // NaN (an empty cell) if a ray found no shock
      for (const char* ray : {"shock_radius_x", "shock_radius_y", "shock_radius_diagonal"}) {
        const double e = std::abs(real(value(last, ray)) - ref) / ref;
        worst = std::isnan(e) || e > worst ? e : worst;
        if (std::isnan(worst)) break;
      }
      r["probe_time"] = num(value(last, "t"));
      r["shock_radius_error"] = num(worst);
      r["radial_p_error"] = num(value(last, "pressure_mean_relative_error_x"));
    }
  if (const auto* wp = child(s, "wall_pressure_probe")) {
    double peak = std::nan("");  // the largest over the probed walls that have one
    for (const auto& [k, w] : *wp)
      if (const double p = real(value(w, "peak_pressure")); std::isfinite(p))
        peak = std::isnan(peak) ? p : std::max(peak, p);
    r["wall_peak_p"] = num(peak);
  }
}

}  // namespace

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> cols = {"status",
                                                "exit_code",
                                                "unstable_time",
                                                "unstable_check",
                                                "t_final",
                                                "steps",
                                                "wall_seconds",
                                                "particles",
                                                "dimension",
                                                "approximation",
                                                "kernel",
                                                "integrator",
                                                "stabilizers",
                                                "boundaries",
                                                "h_factor",
                                                "dt",
                                                "cfl",
                                                "dt_min",
                                                "dt_max",
                                                "l1_rho",
                                                "l1_v",
                                                "l1_p",
                                                "l1_u",
                                                "p1",
                                                "p2",
                                                "p2_p1",
                                                "p2_p1_exact",
                                                "probe_time",
                                                "shock_radius_error",
                                                "radial_p_error",
                                                "wall_peak_p",
                                                "energy_drift"};
  return cols;
}

std::string check_of(const std::string& reason) {
  if (reason.find("non-finite") != std::string::npos) return "nan";
  if (reason.find("non-positive density") != std::string::npos) return "rho";
  if (reason.find("non-positive pressure") != std::string::npos) return "p";
  if (reason.find("speed") != std::string::npos) return "speed";
  if (reason.find("through wall") != std::string::npos) return "wall";
  if (reason.find("time step") != std::string::npos) return "dt";
  return "breakdown";
}

Row read_summary(const std::string& summary_path) {
  pt::ptree s;
  pt::read_json(summary_path, s);
  Row r;
  r["status"] = value(s, "status");
  r["exit_code"] = r["status"] == "completed" ? "0" : r["status"] == "unstable" ? "3" : "1";
  if (const auto* bad = child(s, "instability")) {
    r["unstable_time"] = num(value(*bad, "time"));
    r["unstable_check"] = check_of(value(*bad, "reason"));
  } else if (value(s, "message").rfind("max_steps", 0) == 0) {  // the step collapsed
    r["unstable_time"] = num(value(s, "t_final"));
    r["unstable_check"] = "max_steps";
  }
  for (const char* k : {"t_final", "dt_min", "dt_max"}) r[k] = num(value(s, k));
  for (const char* k : {"steps", "particles", "dimension"}) r[k] = value(s, k);
  r["wall_seconds"] = num(value(s, "wall_seconds"), "%.3f");
  if (const auto* plugins = child(s, "plugins"))
    for (const auto& [section, p] : *plugins) {
      const std::string family = value(p, "family"), name = value(p, "name");
      const std::string col = family == "stabilizer" ? "stabilizers"
                              : family == "boundary" ? "boundaries"
                                                     : family;
      if (col == "stabilizers" || col == "boundaries")
        r[col] += (r[col].empty() ? "" : " ") + name;
      else if (col == "approximation" || col == "kernel" || col == "integrator")
        r[col] = name;
    }
  if (const auto* dv = child(s, "deck_values")) {
    // Deck keys contain '.', so they are looked up among the children, not by path.
    for (const auto& [k, v] : *dv) {
      if (k == "simulation.h_factor") r["h_factor"] = v.data();
      if (k == "simulation.dt") r["dt"] = v.data();
      if (k == "simulation.cfl") r["cfl"] = v.data();
    }
  }
  if (const auto* c = child(s, "conservation"))
    if (const auto* e = child(*c, "energy")) r["energy_drift"] = num(value(*e, "relative_drift"));
  read_probes(s, r);
  return r;
}

void write_csv(const std::string& path, const std::vector<std::string>& axes,
               const std::vector<Case>& cases, const std::vector<std::string>& hashes,
               const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "case";
  for (const auto& a : axes) out << "," << csv_cell(a);
  for (const auto& c : result_columns()) out << "," << c;
  out << "\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    out << hashes[i];
    for (const auto& [axis, v] : cases[i].labels) out << "," << csv_cell(v);
    for (const auto& c : result_columns()) {
      const auto it = rows[i].find(c);
      out << "," << (it == rows[i].end() ? "" : csv_cell(it->second));
    }
    out << "\n";
  }
  write_text_atomically(path, out.str());
}

}  // namespace cspm::study
