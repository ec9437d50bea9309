// Plain CSV grids as the F-16 data files hold them: a header row whose first
// cell names the axes ("alpha_deg\elevator_deg") and whose other cells are
// the column breakpoints (or column names), then one row per row breakpoint.
#pragma once

#include <string>
#include <vector>

#include "bifctl/model/errors.hpp"

namespace bifctl {

struct CsvGrid {
  std::string file;
  std::string corner;                       // top-left cell
  std::vector<std::string> columns;         // header cells after the corner
  std::vector<double> rows;                 // first cell of every data row
  std::vector<std::vector<double>> values;  // values[row][column]
  // The header cells as numbers; InputError naming file, line 1 and column.
  std::vector<double> NumericColumns() const;
  // Values of one column (by header text); InputError if absent.
  std::vector<double> Column(const std::string& name) const;
  std::vector<double> Flattened() const;  // row-major
};

// InputError "file:line:column: ..." naming the field that is malformed.
CsvGrid ParseCsvGrid(const std::string& text, const std::string& file);

}  // namespace bifctl
