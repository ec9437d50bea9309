#include "bifctl/simulate/signals.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <sstream>

#include "bifctl/limits/paths.hpp"
#include "bifctl/limits/utf8.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/source_text.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> Split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!s.empty() && s.back() == separator) parts.push_back("");
  return parts;
}

struct SignalForm {
  SignalKind kind;
  std::vector<const char*> required;
  std::vector<const char*> optional;
};

const std::map<std::string, SignalForm>& Forms() {
  static const std::map<std::string, SignalForm> forms = {
      {"step", {SignalKind::kStep, {"amplitude"}, {"t0", "offset"}}},
      {"pulse", {SignalKind::kPulse, {"width", "amplitude"}, {"t0", "offset"}}},
      {"doublet", {SignalKind::kDoublet, {"width", "amplitude"}, {"t0", "offset"}}},
      {"sweep", {SignalKind::kSweep, {"duration", "f0", "f1", "amplitude"}, {"t0", "offset"}}},
  };
  return forms;
}

std::string Join(const std::vector<const char*>& names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

}  // namespace

std::string ToString(SignalKind kind) {
  switch (kind) {
    case SignalKind::kStep:
      return "step";
    case SignalKind::kPulse:
      return "pulse";
    case SignalKind::kDoublet:
      return "doublet";
    case SignalKind::kSweep:
      return "sweep";
    case SignalKind::kTimeSeries:
      return "csv";
  }
  return "";
}

std::vector<double> Signal::Breakpoints() const {
  switch (kind) {
    case SignalKind::kStep:
      return {start};
    case SignalKind::kPulse:
      return {start, start + width};
    case SignalKind::kDoublet:
      return {start, start + width, start + 2 * width};
    case SignalKind::kSweep:
      return {start, start + duration};
    case SignalKind::kTimeSeries:
      return series->times;
  }
  return {};
}

TimeSeries ReadTimeSeriesCsv(const std::string& path, const std::string& column) {
  std::istringstream in(ReadInputFile(path, "time series file"));
  std::string line;
  int line_number = 0;
  // Every line is UTF-8 (the header's names reach the outputs).
  auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    ++line_number;
    if (const auto at = FindInvalidUtf8(line))
      throw InputError({path, line_number, static_cast<int>(*at) + 1}, "not valid UTF-8 text",
                       EscapeInvalidUtf8(line));
    return true;
  };
  std::vector<std::string> header;
  while (header.empty() && next_line()) {
    if (!Trim(line).empty()) header = Split(line, ',');
  }
  if (header.size() < 2)
    throw InputError({path, line_number, 0},
                     "a time series needs a header with a time column and a "
                     "value column");
  for (auto& h : header) h = Trim(h);
  int value_column = -1;
  for (size_t i = 1; i < header.size(); ++i)
    if (header[i] == column) value_column = static_cast<int>(i);
  if (value_column < 0) {
    if (header.size() != 2) {
      std::string names;
      for (size_t i = 1; i < header.size(); ++i) names += (i > 1 ? ", " : "") + header[i];
      throw InputError({path, line_number, 0},
                       fmt::format("no column '{}' (columns after time: {})", column, names));
    }
    value_column = 1;
  }
  TimeSeries series;
  series.source = fmt::format("{} (column '{}')", path, header[value_column]);
  while (next_line()) {
    if (Trim(line).empty()) continue;
    const auto cells = Split(line, ',');
    if (cells.size() != header.size())
      throw InputError({path, line_number, 0},
                       fmt::format("{} values, the header has {}", cells.size(), header.size()),
                       Abbreviate(line, 120));
    const auto t = ParseValue(cells[0]);
    const auto v = ParseValue(cells[value_column]);
    if (!t || !v) {
      throw InputError({path, line_number, 0},
                       fmt::format("'{}' is not a finite number",
                                   Abbreviate(Trim(t ? cells[value_column] : cells[0]))),
                       Abbreviate(line, 120));
    }
    if (!series.times.empty() && *t <= series.times.back())
      throw InputError({path, line_number, 0}, "times must increase strictly",
                       Abbreviate(line, 120));
    series.times.push_back(*t);
    series.values.push_back(*v);
  }
  if (series.times.empty()) throw InputError({path, line_number, 0}, "the time series has no rows");
  return series;
}

std::optional<Signal> ParseSignal(const std::string& raw, const std::string& what,
                                  const std::string& column) {
  const std::string text = Trim(raw);
  Signal signal;
  signal.text = text;
  if (text.rfind("csv:", 0) == 0) {
    const std::string path = Trim(text.substr(4));
    if (path.empty()) throw InputError(fmt::format("{}: csv: needs a file name", what));
    signal.kind = SignalKind::kTimeSeries;
    signal.series = std::make_shared<const TimeSeries>(ReadTimeSeriesCsv(path, column));
    return signal;
  }
  size_t name_end = 0;
  while (name_end < text.size() && std::isalpha(static_cast<unsigned char>(text[name_end])))
    ++name_end;
  const auto form = Forms().find(text.substr(0, name_end));
  size_t open = name_end;
  while (open < text.size() && std::isspace(static_cast<unsigned char>(text[open]))) ++open;
  if (form == Forms().end() || open >= text.size() || text[open] != '(') return std::nullopt;
  const std::string name = text.substr(0, name_end);
  const std::string usage =
      fmt::format("{}({}{}{})", name, Join(form->second.required),
                  form->second.optional.empty() ? "" : ", optional ", Join(form->second.optional));
  if (text.back() != ')')
    throw InputError(fmt::format("{}: '{}' must end with ')'; usage: {}", what, text, usage));
  signal.kind = form->second.kind;
  std::map<std::string, double> values;
  const std::string inside = text.substr(open + 1, text.size() - open - 2);
  for (const std::string& item : Split(inside, ',')) {
    if (Trim(item).empty()) continue;
    const size_t eq = item.find('=');
    const std::string key = Trim(item.substr(0, eq));
    const bool known = std::any_of(form->second.required.begin(), form->second.required.end(),
                                   [&](const char* k) { return key == k; }) ||
                       std::any_of(form->second.optional.begin(), form->second.optional.end(),
                                   [&](const char* k) { return key == k; });
    if (eq == std::string::npos || !known)
      throw InputError(
          fmt::format("{}: '{}' in '{}' is not key=value with a known key; "
                      "usage: {}",
                      what, Trim(item), text, usage));
    const auto v = ParseValue(item.substr(eq + 1));
    if (!v)
      throw InputError(
          fmt::format("{}: {}: '{}' is not a number", what, key, Trim(item.substr(eq + 1))));
    if (values.count(key))
      throw InputError(fmt::format("{}: '{}' given twice in '{}'", what, key, text));
    values[key] = *v;
  }
  for (const char* key : form->second.required)
    if (!values.count(key))
      throw InputError(fmt::format("{}: '{}' needs {}=...; usage: {}", what, text, key, usage));
  auto get = [&](const char* key) { return values.count(key) ? values[key] : 0.0; };
  signal.start = get("t0");
  signal.offset = get("offset");
  signal.amplitude = get("amplitude");
  signal.width = get("width");
  signal.duration = get("duration");
  signal.f0 = get("f0");
  signal.f1 = get("f1");
  if (values.count("width") && !(signal.width > 0))
    throw InputError(fmt::format("{}: width must be positive in '{}'", what, text));
  if (values.count("duration") && !(signal.duration > 0))
    throw InputError(fmt::format("{}: duration must be positive in '{}'", what, text));
  if (signal.kind == SignalKind::kSweep && (signal.f0 < 0 || signal.f1 < 0))
    throw InputError(fmt::format("{}: frequencies must not be negative in '{}'", what, text));
  return signal;
}

}  // namespace bifctl
