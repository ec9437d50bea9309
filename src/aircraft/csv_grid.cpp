#include "bifctl/aircraft/csv_grid.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>

#include "bifctl/limits/utf8.hpp"
#include "bifctl/model/source_text.hpp"

namespace bifctl {

namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

struct Cell {
  std::string text;
  int column = 1;  // 1-based character column
};

std::vector<Cell> SplitLine(const std::string& line) {
  std::vector<Cell> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const std::string raw =
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t lead = raw.find_first_not_of(" \t");
    cells.push_back(
        {Trim(raw), static_cast<int>(start + (lead == std::string::npos ? 0 : lead)) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

double ParseNumber(const Cell& cell, const std::string& file, int line, const std::string& what) {
  double v = 0.0;
  const char* begin = cell.text.data();
  const char* end = begin + cell.text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (cell.text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw InputError({file, line, cell.column},
                     fmt::format("{}: '{}' is not a finite number", what, Abbreviate(cell.text)));
  }
  return v;
}

}  // namespace

CsvGrid ParseCsvGrid(const std::string& text, const std::string& file) {
  CsvGrid grid;
  grid.file = file;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::vector<int> column_positions;
  while (std::getline(in, line)) {
    ++number;
    // Header cells name axes and columns, which reach the outputs.
    if (const auto at = FindInvalidUtf8(line))
      throw InputError({file, number, static_cast<int>(*at) + 1}, "not valid UTF-8 text",
                       EscapeInvalidUtf8(line));
    if (Trim(line).empty()) continue;
    const std::vector<Cell> cells = SplitLine(line);
    if (grid.corner.empty() && grid.columns.empty()) {
      grid.corner = cells[0].text;
      for (size_t c = 1; c < cells.size(); ++c) {
        grid.columns.push_back(cells[c].text);
        column_positions.push_back(cells[c].column);
      }
      if (grid.columns.empty()) {
        throw InputError({file, number, 1}, "header row: no columns after the axis names");
      }
      continue;
    }
    if (cells.size() != grid.columns.size() + 1) {
      throw InputError({file, number, 1}, fmt::format("row has {} fields, the header has {}",
                                                      cells.size(), grid.columns.size() + 1));
    }
    grid.rows.push_back(ParseNumber(cells[0], file, number, "row breakpoint"));
    std::vector<double> row;
    for (size_t c = 1; c < cells.size(); ++c) {
      row.push_back(
          ParseNumber(cells[c], file, number, fmt::format("column '{}'", grid.columns[c - 1])));
    }
    grid.values.push_back(std::move(row));
  }
  if (grid.rows.empty()) throw InputError({file, number, 0}, "no data rows");
  return grid;
}

std::vector<double> CsvGrid::NumericColumns() const {
  std::vector<double> out;
  for (const std::string& c : columns) {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
    if (c.empty() || ec != std::errc() || ptr != c.data() + c.size() || !std::isfinite(v)) {
      throw InputError(
          {file, 1, 0},
          fmt::format("header: column breakpoint '{}' is not a finite number", Abbreviate(c)));
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> CsvGrid::Column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] == name) {
      std::vector<double> out;
      for (const auto& row : values) out.push_back(row[c]);
      return out;
    }
  }
  throw InputError({file, 1, 0}, fmt::format("header: no column '{}'", name));
}

std::vector<double> CsvGrid::Flattened() const {
  std::vector<double> out;
  for (const auto& row : values) out.insert(out.end(), row.begin(), row.end());
  return out;
}

}  // namespace bifctl
