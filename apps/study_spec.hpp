// A study file (INI): a base deck, fixed --set overrides and axes whose product is the case
// matrix (minus exclusions); each case is a labelled list of overrides of a deck
// (docs/user/studies.md).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cspm::study {

/// One cell of the matrix: its axis values (in axis order), the deck and every --set it runs with.
struct Case {
  std::vector<std::pair<std::string, std::string>> labels;  // axis -> value name
  std::string deck;                                         // path of the deck file
  std::vector<std::string> sets;                            // "section.key=value", in order
  std::string label() const;                                // "axis=value axis=value"
};

/// What plot_study.py is asked to draw (the [charts] section).
struct Charts {
  std::vector<std::string> kinds;              // pareto, convergence, reflection, stability
  std::map<std::string, std::string> options;  // resolution, multiplier, scene, error, reference
};

struct Spec {
  std::string path, name;
  std::vector<std::string> axes;
  std::vector<Case> cases;
  Charts charts;
  int threads_per_job = 1;
};

/// Reads and validates a study file; InputError naming the file, line, key and valid choices.
Spec load_spec(const std::string& path);

}  // namespace cspm::study
