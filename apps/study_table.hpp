// The rows of study.csv: one per case, read from the case's summary.json (or its exit code when
// it has none), in a fixed column order with empty cells for what does not apply.
#pragma once

#include <cspm/study_column.hpp>
#include <map>
#include <string>
#include <vector>

#include "study_spec.hpp"

namespace cspm::study {

using Row = std::map<std::string, std::string>;  // column -> cell

/// The columns after the case hash and the axes, in order: the run's, then those the
/// registered postprocessors declare (in the order of their names), then energy_drift. The
/// plugins must be loaded (check_deck loads a case's).
std::vector<std::string> result_columns();

/// The columns the registered postprocessors declare, in the order of their names.
std::vector<StudyColumn> postprocessor_columns();

/// The row of a finished case from its summary.json; throws std::runtime_error if unreadable.
Row read_summary(const std::string& summary_path);

/// The short name of the stability check behind an instability reason (nan, rho, p, speed,
/// wall, dt, breakdown); a failed run that reached [simulation] max_steps is "max_steps".
std::string check_of(const std::string& reason);

/// Writes study.csv (atomically): case, the axes, then result_columns(); rows in case order.
void write_csv(const std::string& path, const std::vector<std::string>& axes,
               const std::vector<Case>& cases, const std::vector<std::string>& hashes,
               const std::vector<Row>& rows);

}  // namespace cspm::study
