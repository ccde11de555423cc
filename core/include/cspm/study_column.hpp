// A column a postprocessor adds to study.csv: its name and how to read its cell from a case's
// summary.json (the part the postprocessor wrote there).
#pragma once

#include <functional>
#include <string>

namespace cspm {

class Json;

struct StudyColumn {
  std::string name;  // the column's header in study.csv
  std::string doc;   // what it holds, with its unit
  /// The cell's value from the case's whole summary.json; NaN leaves the cell empty (the case
  /// has no such result). The study writes it with 6 significant digits.
  std::function<double(const Json& summary)> value;
};

}  // namespace cspm
