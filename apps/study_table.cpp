// study.csv from the cases' summary.json files (read by nlohmann-json, numbers as numbers):
// status, instability, plugins, time steps, and the columns the postprocessors declare.
#include "study_table.hpp"

#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/json.hpp>
#include <cspm/registry.hpp>
#include <cspm_internal/json_text.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using cspm::internal::OrderedJson;

namespace cspm::study {

namespace {

const OrderedJson* child(const OrderedJson& t, const std::string& key) {
  if (!t.is_object()) return nullptr;
  const auto it = t.find(key);
  return it == t.end() ? nullptr : &*it;
}

/// The number at `key`; NaN when there is none (absent, or null: a probe that found nothing).
double real(const OrderedJson& t, const std::string& key) {
  const auto* c = child(t, key);
  return c && c->is_number() ? c->get<double>() : std::nan("");
}

/// A number re-printed with 6 significant digits ("" when there is none).
std::string num(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// The string at `key`, or an integer's digits; "" for anything else.
std::string text(const OrderedJson& t, const std::string& key) {
  const auto* c = child(t, key);
  if (!c) return "";
  if (c->is_string()) return c->get<std::string>();
  if (c->is_number_integer()) return std::to_string(c->get<long>());
  return "";
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

/// The postprocessors' columns, from the case's whole summary.json.
void read_postprocessor_columns(const OrderedJson& s, Row& r) {
  const Json summary = internal::from_ordered_json(s);
  for (const StudyColumn& c : postprocessor_columns()) r[c.name] = num(c.value(summary));
}

}  // namespace

std::vector<StudyColumn> postprocessor_columns() {
  std::vector<StudyColumn> out;
  const auto& reg = Registry::instance();
  for (const auto& name : reg.names(FamilyOf<Postprocessor>::name)) {
    const auto& cols = reg.find(FamilyOf<Postprocessor>::name, name)->study_columns;
    out.insert(out.end(), cols.begin(), cols.end());
  }
  return out;
}

std::vector<std::string> result_columns() {
  std::vector<std::string> out = {"status",      "exit_code",     "unstable_time", "unstable_check",
                                  "t_final",     "steps",         "wall_seconds",  "particles",
                                  "dimension",   "approximation", "kernel",        "integrator",
                                  "stabilizers", "boundaries",    "h_factor",      "dt",
                                  "cfl",         "dt_min",        "dt_max"};
  for (const StudyColumn& c : postprocessor_columns()) out.push_back(c.name);
  out.push_back("energy_drift");  // last, as before the postprocessors declared theirs
  return out;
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
  const OrderedJson s = internal::read_json_file(summary_path);
  Row r;
  r["status"] = text(s, "status");
  const std::string& st = r["status"];
  r["exit_code"] = st == "completed"     ? "0"
                   : st == "unstable"    ? "3"
                   : st == "interrupted" ? "4"
                   : st == "max_steps"   ? "6"
                                         : "1";
  if (const auto* bad = child(s, "instability")) {
    r["unstable_time"] = num(real(*bad, "time"));
    r["unstable_check"] = check_of(text(*bad, "reason"));
  } else if (r["status"] == "max_steps") {  // the step collapsed
    r["unstable_time"] = num(real(s, "t_final"));
    r["unstable_check"] = "max_steps";
  }
  for (const char* k : {"t_final", "dt_min", "dt_max"}) r[k] = num(real(s, k));
  for (const char* k : {"steps", "particles", "dimension"}) r[k] = text(s, k);
  r["wall_seconds"] = num(real(s, "wall_seconds"), "%.3f");
  if (const auto* plugins = child(s, "plugins"); plugins && plugins->is_object())
    for (const auto& [section, p] : plugins->items()) {
      const std::string family = text(p, "family"), name = text(p, "name");
      const std::string col = family == "stabilizer" ? "stabilizers"
                              : family == "boundary" ? "boundaries"
                                                     : family;
      if (col == "stabilizers" || col == "boundaries")
        r[col] += (r[col].empty() ? "" : " ") + name;
      else if (col == "approximation" || col == "kernel" || col == "integrator")
        r[col] = name;
    }
  // The deck's text as written (deck_values), not a re-printed number.
  if (const auto* dv = child(s, "deck_values")) {
    r["h_factor"] = text(*dv, "simulation.h_factor");
    r["dt"] = text(*dv, "simulation.dt");
    r["cfl"] = text(*dv, "simulation.cfl");
  }
  if (const auto* c = child(s, "conservation"))
    if (const auto* e = child(*c, "energy")) r["energy_drift"] = num(real(*e, "relative_drift"));
  read_postprocessor_columns(s, r);
  return r;
}

void write_csv(const std::string& path, const std::vector<std::string>& axes,
               const std::vector<Case>& cases, const std::vector<std::string>& hashes,
               const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "case";
  for (const auto& a : axes) out << "," << csv_cell(a);
  const std::vector<std::string> columns = result_columns();
  for (const auto& c : columns) out << "," << c;
  out << "\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    out << hashes[i];
    for (const auto& [axis, v] : cases[i].labels) out << "," << csv_cell(v);
    for (const auto& c : columns) {
      const auto it = rows[i].find(c);
      out << "," << (it == rows[i].end() ? "" : csv_cell(it->second));
    }
    out << "\n";
  }
  write_text_atomically(path, out.str());
}

}  // namespace cspm::study
