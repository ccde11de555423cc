// study.csv from the cases' summary.json files (Boost.PropertyTree JSON reader): status,
// instability, plugins, time steps, and the columns the postprocessors declare (StudyColumn).
#include "study_table.hpp"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/json.hpp>
#include <cspm/registry.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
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

/// The postprocessors' columns, from the case's whole summary.json.
void read_postprocessor_columns(const std::string& summary_path, Row& r) {
  std::ifstream in(summary_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const Json summary = Json::parse(text.str());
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
  read_postprocessor_columns(summary_path, r);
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
