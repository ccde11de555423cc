// A run's output files besides the frames: final.csv (the particles at t_final) and summary.json
// (status, conservation, the postprocessors' parts, statistics; docs/user/outputs.md).
#pragma once

#include <cspm/deck.hpp>
#include <cspm/json.hpp>
#include <cspm/particles.hpp>
#include <cspm/simulation.hpp>
#include <cspm/wall.hpp>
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

/// final.csv: a header line, then x, v, rho, p, u, h, m of each owned particle (the shortest text
/// that reads back exactly).
template <int Dim>
std::string csv_text(const Particles<Dim>& ps);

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
  int threads;
  long frames;
  const Totals<Dim>& initial;
  const Totals<Dim>& final_totals;
  const Instability<Dim>* instability;
};

/// The text of summary.json.
template <int Dim>
std::string summary_json(const SummaryInput<Dim>& in);

}  // namespace cspm
