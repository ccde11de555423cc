// A run's output files besides the frames: final.csv (the particles at t_final) and summary.json
// (status, conservation, the postprocessors' parts, statistics; docs/user/outputs.md).
#pragma once

#include <chrono>
#include <cspm/deck.hpp>
#include <cspm/json.hpp>
#include <cspm/particles.hpp>
#include <cspm/simulation.hpp>
#include <cspm/wall.hpp>
#include <cspm_internal/json_text.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "model.hpp"
#include "monitor.hpp"

namespace cspm {

/// Conserved totals over the owned particles.
template <int Dim>
struct Totals {
  double mass = 0, energy = 0;
  Vec<Dim> momentum = Vec<Dim>::Zero();
};

template <int Dim>
Totals<Dim> totals(const Particles<Dim>& ps);

/// final.csv: a header line, then x, v, rho, p, u, h, m (the shortest text that reads back
/// exactly) and id of each owned particle; id last, so that readers by column index still work.
template <int Dim>
std::string csv_text(const Particles<Dim>& ps);

/// Who made the run, how and when: summary.json's "run" and run.log's first lines.
struct RunInfo {
  std::vector<std::string> command;  // the program's arguments, the program first
  std::string date;                  // the start, ISO 8601 UTC
  std::string host;
  int threads = 1;             // OpenMP threads of the time loop
  internal::OrderedJson deck;  // every section the run read, each key after defaults, typed
};

/// "2025-01-31T12:34:56Z"
std::string iso8601_utc(std::chrono::system_clock::time_point t);
/// The machine's host name ("" if it has none).
std::string host_name();
/// summary.json's "run": RunInfo, with the program's version, plugin ABI and build flavour.
internal::OrderedJson run_json(const RunInfo& run);

/// What summary.json reports. The pointers are null when the run has no such thing.
template <int Dim>
struct SummaryInput {
  const RunResult& result;
  const Deck& deck;
  const Settings& settings;
  const std::vector<UsedPlugin>& plugins;
  const std::map<std::string, double>& statistics;  // of the plugins and the neighbour search
  const std::vector<Wall<Dim>>& walls;
  /// The postprocessors' parts, added to the whole summary after "walls" and before "statistics".
  std::function<void(Json& summary)> add_parts;
  const std::map<std::string, double>& phase_seconds;
  long rate_evaluations;
  double dt_min, dt_max;
  const RunInfo& run;
  long frames;
  const Totals<Dim>& initial;
  const Totals<Dim>& final_totals;
  const Instability<Dim>* instability;
};

/// The text of summary.json.
template <int Dim>
std::string summary_json(const SummaryInput<Dim>& in);

}  // namespace cspm
