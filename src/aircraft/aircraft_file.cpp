#include "bifctl/aircraft/aircraft_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "bifctl/aircraft/atmosphere.hpp"
#include "bifctl/aircraft/csv_grid.hpp"
#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/rigid_body.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/expression.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/tape.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

using std::cos, std::sin;

constexpr int kCoefficientCount = 6;
const char* const kCoefficientNames[kCoefficientCount] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};

// The variables every build-up can use, in the order they are stored at the
// start of the evaluation environment; the controls follow, then the
// variables of [variables].
enum BaseVariable {
  kSpeed,
  kAlpha,
  kBeta,
  kPhi,
  kTheta,
  kRollRate,
  kPitchRate,
  kYawRate,
  kAltitude,
  kMach,
  kDynamicPressure,
  kDensity,
  kPower,
  kXcg,
  kWingArea,
  kSpan,
  kChord,
  kReferenceCg,
  kGravity,
  kBaseVariableCount
};

// Parameters after the controls, in the order of the F-16 built-ins (so an
// aircraft file and the built-in take the same parameter vector).
enum CommonParameter {
  kParameterXcg,
  kParameterMass,
  kParameterIxx,
  kParameterIyy,
  kParameterIzz,
  kParameterIxz,
  kParameterIxy,
  kParameterIyz,
  kParameterEngineMomentum,
  kParameterThrustPitch,
  kParameterThrustYaw,
  kParameterNozzleArm,
  kParameterGravity,
  kCommonParameterCount
};

enum class AtmosphereModel { kStevensLewis, kIsa };
enum class EngineType { kNone, kStevensLewis, kTable };

constexpr double kFoot = 0.3048;
constexpr double kSlugPerCubicFootInSi = 4.4482216152605 / kFoot / (kFoot * kFoot * kFoot);
constexpr double kPsfInSi = 4.4482216152605 / (kFoot * kFoot);

// One term of a build-up: a table value or an expression (results of the
// tape), times an optional multiplier (a tape result).
struct Term {
  int table = -1;
  int value_result = -1;
  int multiplier_result = -1;
};

struct TableUse {
  GriddedTable table;
  std::vector<int> variable;  // environment index per axis
  std::vector<double> scale;  // variable value -> axis unit
};

}  // namespace

struct AircraftDefinition {
  AircraftForm form = AircraftForm::kFlight;
  UnitSystem units = UnitSystem::kEnglish;
  double wing_area = 0, span = 0, chord = 0;
  std::optional<double> reference_cg;
  AtmosphereModel atmosphere = AtmosphereModel::kStevensLewis;
  int control_count = 0;
  EngineType engine = EngineType::kNone;
  int throttle_control = -1;
  int idle_table = -1, military_table = -1, maximum_table = -1;
  double gearing_breakpoint = 0;
  std::vector<double> gearing_below, gearing_above;  // ascending powers of throttle
  std::vector<Term> thrust_terms;
  int variable_count = 0;  // [variables], stored after the controls
  Tape tape;
  std::vector<TableUse> tables;
  std::array<std::vector<Term>, kCoefficientCount> coefficients;
  std::vector<std::string> equation_text;
  int environment_size() const { return kBaseVariableCount + control_count + variable_count; }
};

std::string ToString(AircraftForm form) {
  switch (form) {
    case AircraftForm::kFull:
      return "full";
    case AircraftForm::kFlight:
      return "flight";
    case AircraftForm::kLongitudinal:
      return "longitudinal";
    case AircraftForm::kRollCoupling:
      return "roll_coupling";
    case AircraftForm::kRollCouplingWithGravity:
      return "roll_coupling_gravity";
  }
  return "flight";
}

std::optional<AircraftForm> AircraftFormFromString(const std::string& text) {
  for (AircraftForm form : {AircraftForm::kFull, AircraftForm::kFlight, AircraftForm::kLongitudinal,
                            AircraftForm::kRollCoupling, AircraftForm::kRollCouplingWithGravity}) {
    if (ToString(form) == text) return form;
  }
  return std::nullopt;
}

namespace {

std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best_name;
  // At most two edits, fewer for short names ("U" is not a typo of "T1").
  int best = std::min(3, static_cast<int>(name.size()) / 2 + 2);
  for (const std::string& candidate : candidates) {
    const int d = EditDistance(name, candidate);
    if (d < best) best = d, best_name = candidate;
  }
  return best_name;
}

std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string closest = ClosestName(name, candidates);
  return closest.empty() ? "" : fmt::format(" (did you mean '{}'?)", closest);
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "number";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date or time";
  }
}

// A named variable a build-up can refer to, with its unit.
struct VariableInfo {
  int environment_index;
  Unit unit;
  int32_t slot = -1;  // [variables]: the slot of its value in the program
};

class AircraftLoader {
 public:
  AircraftLoader(std::string text, std::string file, std::string base_directory,
                 const AircraftFileOptions& options)
      : text_(std::move(text)),
        file_(std::move(file)),
        base_directory_(std::move(base_directory)),
        options_(options) {
    std::istringstream in(text_);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }

  void Load(AircraftDefinition* definition, ModelInfo* info);

 private:
  using Fields = std::vector<std::pair<std::string, const toml::node*>>;

  SourceLocation At(const toml::source_position& pos) const {
    return {file_, static_cast<int>(pos.line), static_cast<int>(pos.column)};
  }
  SourceLocation At(const toml::node& node) const {
    const auto pos = node.source().begin;
    if (pos.line == 0) return {file_, 1, 1};
    return At(pos);
  }
  SourceLocation KeyOf(const toml::node& node) const {
    auto it = key_position_.find(&node);
    return it == key_position_.end() ? At(node) : At(it->second);
  }
  std::string Excerpt(const SourceLocation& where, int length) const {
    if (where.line <= 0 || where.line > static_cast<int>(lines_.size())) return "";
    std::string caret(std::max(where.column - 1, 0), ' ');
    caret += '^';
    if (length > 1) caret += std::string(length - 1, '~');
    return lines_[where.line - 1] + "\n    " + caret;
  }
  [[noreturn]] void Fail(const SourceLocation& where, const std::string& message,
                         int length = 1) const {
    throw InputError(where, message, Excerpt(where, length));
  }
  // Character `offset` of a single-line string value.
  SourceLocation InString(const toml::node& node, int offset) const {
    SourceLocation where = At(node);
    where.column += 1 + offset;
    return where;
  }

  // The entries of a table in file order, each checked against `known`
  // (unknown: an error at the key with the closest known name).
  Fields Entries(const toml::table& table, const std::string& path,
                 const std::vector<std::string>& known) {
    Fields entries;
    for (const auto& [key, node] : table) {
      entries.emplace_back(std::string(key.str()), &node);
      key_position_[&node] = key.source().begin;
    }
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      const auto pa = a.second->source().begin, pb = b.second->source().begin;
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    if (!known.empty()) {
      for (const auto& [key, node] : entries) {
        if (std::find(known.begin(), known.end(), key) == known.end()) {
          Fail(KeyOf(*node),
               fmt::format("{}: unknown field '{}'{} (known: {})", Field(path, key), key,
                           DidYouMean(key, known), Join(known)),
               static_cast<int>(key.size()));
        }
      }
    }
    return entries;
  }
  static std::string Field(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static const toml::node* Find(const Fields& fields, const std::string& key) {
    for (const auto& [k, node] : fields)
      if (k == key) return node;
    return nullptr;
  }
  const toml::node& Required(const Fields& fields, const std::string& path, const std::string& key,
                             const SourceLocation& table_where) const {
    if (const toml::node* node = Find(fields, key)) return *node;
    Fail(table_where, fmt::format("{}: missing required field '{}'", Field(path, key), key));
  }
  const toml::table& AsTable(const toml::node& node, const std::string& path) const {
    if (!node.is_table()) {
      Fail(At(node), fmt::format("{}: expected a table, got a {}", path, TypeName(node)));
    }
    return *node.as_table();
  }
  std::string String(const toml::node& node, const std::string& path) const {
    if (auto s = node.value<std::string>()) return *s;
    Fail(At(node), fmt::format("{}: expected a string, got a {}", path, TypeName(node)));
  }
  double Number(const toml::node& node, const std::string& path) const {
    if (node.is_number()) return *node.value<double>();
    Fail(At(node), fmt::format("{}: expected a number, got a {}", path, TypeName(node)));
  }
  std::vector<double> Numbers(const toml::node& node, const std::string& path) const {
    if (!node.is_array()) {
      Fail(At(node),
           fmt::format("{}: expected an array of numbers, got a {}", path, TypeName(node)));
    }
    std::vector<double> out;
    int k = 0;
    for (const toml::node& item : *node.as_array()) {
      out.push_back(Number(item, fmt::format("{}[{}]", path, k++)));
    }
    return out;
  }
  Unit UnitOf(const toml::node& node, const std::string& path) const {
    const std::string text = String(node, path);
    std::string why;
    if (auto unit = ParseUnit(text, &why)) return *unit;
    Fail(InString(node, 0), fmt::format("{}: {}", path, why), std::max<int>(1, text.size()));
  }
  // A quantity: "300 ft^2" (number and unit) converted into the model's unit
  // system, or a bare number when the quantity is dimensionless.
  double Quantity(const toml::node& node, const std::string& path, const Dimension& expected) const;
  // A value in a given unit (controls): "0.5 deg" converted to `unit`.
  double QuantityIn(const toml::node& node, const std::string& path, const Unit& unit) const;

  void LoadTable(const std::string& name, const toml::node& node, AircraftDefinition* d);
  std::vector<Term> LoadTerms(const toml::node& node, const std::string& path, bool tables_only,
                              const Dimension& table_dimension);
  int CompileExpression(const toml::node& node, const std::string& path, const std::string& text);

  std::string text_, file_, base_directory_;
  AircraftFileOptions options_;
  std::vector<std::string> lines_;
  std::map<const toml::node*, toml::source_position> key_position_;
  UnitSystem units_ = UnitSystem::kEnglish;
  Interpolation default_interpolation_ = Interpolation::kCubicSpline;
  std::map<std::string, VariableInfo> variables_;
  std::vector<std::string> variable_names_;
  std::map<std::string, int> table_index_;
  std::vector<std::string> table_names_;
  std::vector<Dimension> table_dimension_;
  std::vector<std::string> table_unit_text_;
  TapeBuilder builder_;
  std::vector<int32_t> results_;  // tape slots, in result order
};

}  // namespace

double AircraftLoader::Quantity(const toml::node& node, const std::string& path,
                                const Dimension& expected) const {
  const bool dimensionless = expected == Dimension{};
  if (node.is_number()) {
    if (dimensionless) return *node.value<double>();
    Fail(At(node), fmt::format("{}: a {} needs a unit, e.g. \"{} {}\"", path, expected.ToString(),
                               *node.value<double>(), SystemUnitText(expected, units_)));
  }
  if (!node.is_string()) {
    Fail(At(node), fmt::format("{}: expected a quantity such as \"{}\", got a {}", path,
                               dimensionless ? "0.35" : "1 " + SystemUnitText(expected, units_),
                               TypeName(node)));
  }
  const std::string text = *node.value<std::string>();
  double value = 0.0;
  const char* begin = text.data();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin) {
    Fail(InString(node, 0), fmt::format("{}: '{}' does not start with a number", path, text),
         std::max<int>(1, text.size()));
  }
  const size_t unit_offset = static_cast<size_t>(end - begin);
  std::string unit_text = text.substr(unit_offset);
  const size_t lead = unit_text.find_first_not_of(' ');
  unit_text = lead == std::string::npos ? "" : unit_text.substr(lead);
  if (unit_text.empty()) {
    if (dimensionless) return value;
    Fail(InString(node, 0),
         fmt::format("{}: '{}' has no unit (a {}, e.g. \"{} {}\")", path, text, expected.ToString(),
                     value, SystemUnitText(expected, units_)),
         std::max<int>(1, text.size()));
  }
  std::string why;
  const std::optional<Unit> unit = ParseUnit(unit_text, &why);
  const int unit_column = static_cast<int>(unit_offset + (lead == std::string::npos ? 0 : lead));
  if (!unit) {
    Fail(InString(node, unit_column), fmt::format("{}: {}", path, why),
         std::max<int>(1, unit_text.size()));
  }
  if (!(unit->dimension == expected)) {
    Fail(InString(node, unit_column),
         fmt::format("{}: unit '{}' is a {}, expected a {} (e.g. {})", path, unit_text,
                     unit->dimension.ToString(), expected.ToString(),
                     SystemUnitText(expected, units_)),
         std::max<int>(1, unit_text.size()));
  }
  const double factor = unit->InSystem(units_);
  return factor == 1.0 ? value : value * factor;
}

double AircraftLoader::QuantityIn(const toml::node& node, const std::string& path,
                                  const Unit& unit) const {
  const double in_system = Quantity(node, path, unit.dimension);
  const double factor = unit.InSystem(units_);
  return factor == 1.0 ? in_system : in_system / factor;
}

int AircraftLoader::CompileExpression(const toml::node& node, const std::string& path,
                                      const std::string& text) {
  std::unique_ptr<Expression> expression;
  try {
    expression = ParseExpression(text);
  } catch (const ExpressionError& e) {
    Fail(InString(node, e.offset), fmt::format("{}: {}", path, e.what()), std::max(e.length, 1));
  }
  const int32_t slot = builder_.Compile(*expression, [&](const Expression& symbol) -> SymbolRef {
    auto it = variables_.find(symbol.name);
    if (it == variables_.end()) {
      Fail(InString(node, symbol.offset),
           fmt::format("{}: unknown variable '{}'{} (known: {})", path, symbol.name,
                       DidYouMean(symbol.name, variable_names_), Join(variable_names_)),
           static_cast<int>(symbol.name.size()));
    }
    // [variables] are slots of this program; the rest are read from the
    // environment.
    if (it->second.slot >= 0) return {SymbolRef::Kind::kSlot, it->second.slot};
    const int index = it->second.environment_index;
    return {SymbolRef::Kind::kState, index};
  });
  results_.push_back(slot);
  return static_cast<int>(results_.size()) - 1;
}

namespace {

// Mirrors a table given for axis >= 0 (first breakpoint 0) onto the
// negative side: odd (f(-x) = -f(x), e.g. a rolling moment in sideslip) or
// even. For linear interpolation this is the book's sign(beta) f(|beta|)
// exactly; the spline through the mirrored data is smooth through 0.
void Mirror(int axis, bool odd, std::vector<TableAxis>* axes, std::vector<double>* values) {
  const std::vector<double> half = (*axes)[axis].breakpoints;
  const int n = static_cast<int>(half.size());
  std::vector<double> full;
  for (int j = n - 1; j >= 1; --j) full.push_back(-half[j]);
  full.insert(full.end(), half.begin(), half.end());
  size_t inner = 1, outer = 1;
  for (size_t k = axis + 1; k < axes->size(); ++k) inner *= (*axes)[k].breakpoints.size();
  for (int k = 0; k < axis; ++k) outer *= (*axes)[k].breakpoints.size();
  std::vector<double> mirrored;
  mirrored.reserve(values->size() * 2);
  for (size_t o = 0; o < outer; ++o) {
    for (int j = 0; j < 2 * n - 1; ++j) {
      const int source = j < n - 1 ? n - 1 - j : j - (n - 1);
      const double sign = (j < n - 1 && odd) ? -1.0 : 1.0;
      for (size_t i = 0; i < inner; ++i) {
        mirrored.push_back(sign * (*values)[(o * n + source) * inner + i]);
      }
    }
  }
  (*axes)[axis].breakpoints = full;
  *values = std::move(mirrored);
}

}  // namespace

void AircraftLoader::LoadTable(const std::string& name, const toml::node& node,
                               AircraftDefinition* d) {
  const std::string path = "tables." + name;
  const toml::table& table = AsTable(node, path);
  const Fields fields = Entries(
      table, path, {"axes", "values", "csv", "column", "unit", "interpolation", "description"});
  const SourceLocation where = KeyOf(node);
  const toml::node& axes_node = Required(fields, path, "axes", where);
  if (!axes_node.is_array() || axes_node.as_array()->empty() ||
      axes_node.as_array()->size() > GriddedTable::kMaxAxes) {
    Fail(At(axes_node), fmt::format("{}.axes: expected an array of 1 to {} axis tables", path,
                                    GriddedTable::kMaxAxes));
  }
  const Unit value_unit = Find(fields, "unit") ? UnitOf(*Find(fields, "unit"), path + ".unit")
                                               : *ParseUnit("1", nullptr);
  Interpolation interpolation = default_interpolation_;
  if (const toml::node* i = Find(fields, "interpolation")) {
    const std::string text = String(*i, path + ".interpolation");
    auto parsed = InterpolationFromString(text);
    if (!parsed) {
      Fail(At(*i), fmt::format("{}.interpolation: '{}' is not an interpolation (linear, spline)",
                               path, text));
    }
    interpolation = *parsed;
  }
  if (options_.interpolation) interpolation = *options_.interpolation;

  TableUse use;
  std::vector<TableAxis> axes;
  std::vector<std::pair<int, bool>> mirrors;  // axis, odd
  std::vector<const toml::node*> breakpoint_nodes;
  int k = 0;
  for (const toml::node& axis_node : *axes_node.as_array()) {
    const std::string axis_path = fmt::format("{}.axes[{}]", path, k);
    const toml::table& axis_table = AsTable(axis_node, axis_path);
    const Fields axis_fields =
        Entries(axis_table, axis_path, {"variable", "unit", "breakpoints", "mirror"});
    const toml::node& variable_node = Required(axis_fields, axis_path, "variable", At(axis_node));
    const std::string variable = String(variable_node, axis_path + ".variable");
    auto it = variables_.find(variable);
    if (it == variables_.end()) {
      Fail(At(variable_node),
           fmt::format("{}.variable: unknown variable '{}'{} (known: {})", axis_path, variable,
                       DidYouMean(variable, variable_names_), Join(variable_names_)),
           static_cast<int>(variable.size()) + 2);
    }
    Unit axis_unit = *ParseUnit("1", nullptr);
    const toml::node* unit_node = Find(axis_fields, "unit");
    if (unit_node) axis_unit = UnitOf(*unit_node, axis_path + ".unit");
    if (!(axis_unit.dimension == it->second.unit.dimension)) {
      Fail(unit_node ? At(*unit_node) : At(axis_node),
           fmt::format("{}.unit: '{}' is a {}, but variable '{}' is a {} (unit {})", axis_path,
                       axis_unit.text, axis_unit.dimension.ToString(), variable,
                       it->second.unit.dimension.ToString(), it->second.unit.text));
    }
    const double from = it->second.unit.InSystem(units_), to = axis_unit.InSystem(units_);
    use.variable.push_back(it->second.environment_index);
    use.scale.push_back(from == to ? 1.0 : from / to);
    TableAxis axis{variable, axis_unit.text, {}};
    const toml::node* breakpoints = Find(axis_fields, "breakpoints");
    breakpoint_nodes.push_back(breakpoints);
    if (breakpoints) axis.breakpoints = Numbers(*breakpoints, axis_path + ".breakpoints");
    if (const toml::node* m = Find(axis_fields, "mirror")) {
      const std::string kind = String(*m, axis_path + ".mirror");
      if (kind != "odd" && kind != "even") {
        Fail(At(*m), fmt::format("{}.mirror: '{}' must be \"odd\" or \"even\"", axis_path, kind));
      }
      mirrors.push_back({k, kind == "odd"});
    }
    axes.push_back(std::move(axis));
    ++k;
  }

  std::vector<double> values;
  const toml::node* csv = Find(fields, "csv");
  const toml::node* inline_values = Find(fields, "values");
  if ((csv != nullptr) == (inline_values != nullptr)) {
    Fail(where,
         fmt::format("{}: give either 'values' (with breakpoints on every axis) or 'csv'", path));
  }
  if (csv) {
    const std::string relative = String(*csv, path + ".csv");
    const std::filesystem::path file = std::filesystem::path(base_directory_) / relative;
    std::ifstream in(file);
    if (!in) {
      Fail(At(*csv),
           fmt::format("{}.csv: cannot read '{}' (resolved to '{}')", path, relative,
                       file.lexically_normal().string()),
           static_cast<int>(relative.size()) + 2);
    }
    RecordInputFile(file.string());
    std::stringstream s;
    s << in.rdbuf();
    const CsvGrid grid = ParseCsvGrid(s.str(), file.lexically_normal().string());
    const toml::node* column = Find(fields, "column");
    const int expected_rank = column ? 1 : 2;
    if (static_cast<int>(axes.size()) != expected_rank) {
      Fail(At(axes_node),
           fmt::format(
               "{}.axes: {} has {} axes ({}), the table gives {}", path, relative, expected_rank,
               column ? "rows, one column selected" : "rows and header columns", axes.size()));
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      if (breakpoint_nodes[a]) {
        Fail(At(*breakpoint_nodes[a]),
             fmt::format("{}.axes[{}].breakpoints: the breakpoints come from {}", path, a,
                         relative));
      }
    }
    axes[0].breakpoints = grid.rows;
    if (column) {
      values = grid.Column(String(*column, path + ".column"));
    } else {
      axes[1].breakpoints = grid.NumericColumns();
      values = grid.Flattened();
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto& b = axes[a].breakpoints;
      for (size_t i = 0; i + 1 < b.size(); ++i) {
        if (!(b[i + 1] > b[i])) {
          Fail(At(*csv), fmt::format("{}.csv: breakpoints of axis {} ({}) in {} must increase "
                                     "strictly: {} then {}",
                                     path, a, axes[a].name, relative, b[i], b[i + 1]));
        }
      }
    }
  } else {
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string axis_path = fmt::format("{}.axes[{}]", path, a);
      if (!breakpoint_nodes[a]) {
        Fail(At(*axes_node.as_array()->get(a)),
             fmt::format("{}: missing required field 'breakpoints' (inline values)", axis_path));
      }
      const auto& b = axes[a].breakpoints;
      if (b.size() < 2) {
        Fail(At(*breakpoint_nodes[a]),
             fmt::format("{}.breakpoints: at least 2 breakpoints needed", axis_path));
      }
      for (size_t i = 0; i + 1 < b.size(); ++i) {
        if (!(b[i + 1] > b[i])) {
          Fail(At(*breakpoint_nodes[a]->as_array()->get(i + 1)),
               fmt::format("{}.breakpoints: breakpoints must increase strictly: [{}] = {} then "
                           "[{}] = {}",
                           axis_path, i, b[i], i + 1, b[i + 1]));
        }
      }
    }
    // Nested arrays, the last axis innermost.
    std::function<void(const toml::node&, size_t, const std::string&)> read =
        [&](const toml::node& v, size_t depth, const std::string& at) {
          const size_t n = axes[depth].breakpoints.size();
          if (!v.is_array() || v.as_array()->size() != n) {
            Fail(At(v), fmt::format("{}: table shape mismatch: expected an array of {} values "
                                    "along axis {} ({}, {} breakpoints), got {}",
                                    at, n, depth, axes[depth].name, n,
                                    v.is_array() ? fmt::format("{} entries", v.as_array()->size())
                                                 : std::string("a ") + TypeName(v)));
          }
          size_t i = 0;
          for (const toml::node& item : *v.as_array()) {
            const std::string item_path = fmt::format("{}[{}]", at, i++);
            if (depth + 1 == axes.size()) {
              values.push_back(Number(item, item_path));
            } else {
              read(item, depth + 1, item_path);
            }
          }
        };
    read(*inline_values, 0, path + ".values");
  }
  for (const auto& [axis, odd] : mirrors) {
    if (axes[axis].breakpoints.front() != 0.0) {
      Fail(At(axes_node), fmt::format("{}.axes[{}].mirror: the first breakpoint must be 0 (the "
                                      "data are given for {} >= 0)",
                                      path, axis, axes[axis].name));
    }
    Mirror(axis, odd, &axes, &values);
  }
  const double factor = value_unit.InSystem(units_);
  if (factor != 1.0) {
    for (double& v : values) v *= factor;
  }
  try {
    use.table = GriddedTable(name, value_unit.text, axes, values, interpolation);
  } catch (const InputError& e) {
    Fail(where, fmt::format("{}: {}", path, e.what()));
  }
  table_index_[name] = static_cast<int>(d->tables.size());
  table_names_.push_back(name);
  table_dimension_.push_back(value_unit.dimension);
  table_unit_text_.push_back(value_unit.text);
  d->tables.push_back(std::move(use));
}

std::vector<Term> AircraftLoader::LoadTerms(const toml::node& node, const std::string& path,
                                            bool tables_only, const Dimension& table_dimension) {
  if (!node.is_array()) {
    Fail(At(node), fmt::format("{}: expected an array of terms, e.g. [{{ table = \"...\" }}], "
                               "got a {}",
                               path, TypeName(node)));
  }
  std::vector<Term> terms;
  int k = 0;
  for (const toml::node& term_node : *node.as_array()) {
    const std::string term_path = fmt::format("{}[{}]", path, k++);
    const toml::table& table = AsTable(term_node, term_path);
    const Fields fields = Entries(
        table, term_path, {"table", "polynomial", "expression", "multiplier", "description"});
    const toml::node* table_name = Find(fields, "table");
    const toml::node* polynomial = Find(fields, "polynomial");
    const toml::node* expression = Find(fields, "expression");
    const int kinds = (table_name != nullptr) + (polynomial != nullptr) + (expression != nullptr);
    if (kinds != 1) {
      Fail(At(term_node), fmt::format("{}: a term is exactly one of 'table', 'polynomial', "
                                      "'expression' (with an optional 'multiplier')",
                                      term_path));
    }
    if (tables_only && !table_name) {
      Fail(At(term_node), fmt::format("{}: thrust terms must be tables (their values carry the "
                                      "force unit)",
                                      term_path));
    }
    Term term;
    if (table_name) {
      const std::string name = String(*table_name, term_path + ".table");
      auto it = table_index_.find(name);
      if (it == table_index_.end()) {
        Fail(At(*table_name),
             fmt::format("{}.table: unknown table '{}'{} (tables: {})", term_path, name,
                         DidYouMean(name, table_names_), Join(table_names_)),
             static_cast<int>(name.size()) + 2);
      }
      if (!(table_dimension_[it->second] == table_dimension)) {
        Fail(At(*table_name),
             fmt::format("{}.table: table '{}' holds a {} ({}), this build-up needs a {}",
                         term_path, name, table_dimension_[it->second].ToString(),
                         table_unit_text_[it->second], table_dimension.ToString()));
      }
      term.table = it->second;
    } else if (polynomial) {
      const std::string poly_path = term_path + ".polynomial";
      const Fields poly_fields =
          Entries(AsTable(*polynomial, poly_path), poly_path, {"variable", "coefficients"});
      const toml::node& variable_node =
          Required(poly_fields, poly_path, "variable", At(*polynomial));
      const std::string variable = String(variable_node, poly_path + ".variable");
      if (!variables_.count(variable)) {
        Fail(At(variable_node),
             fmt::format("{}.variable: unknown variable '{}'{} (known: {})", poly_path, variable,
                         DidYouMean(variable, variable_names_), Join(variable_names_)),
             static_cast<int>(variable.size()) + 2);
      }
      const std::vector<double> c =
          Numbers(Required(poly_fields, poly_path, "coefficients", At(*polynomial)),
                  poly_path + ".coefficients");
      if (c.empty()) {
        Fail(At(*polynomial), fmt::format("{}.coefficients: at least one coefficient", poly_path));
      }
      // c0 + c1 x + c2 x^2 ... as an expression of the program.
      std::string text;
      for (size_t i = 0; i < c.size(); ++i) {
        if (c[i] == 0.0) continue;
        const std::string coefficient = fmt::format("({:.17g})", c[i]);
        text += (text.empty() ? "" : " + ") +
                (i == 0   ? coefficient
                 : i == 1 ? fmt::format("{}*{}", coefficient, variable)
                          : fmt::format("{}*{}^{}", coefficient, variable, i));
      }
      if (text.empty()) text = "0";
      term.value_result = CompileExpression(variable_node, poly_path, text);
    } else {
      const std::string text = String(*expression, term_path + ".expression");
      term.value_result = CompileExpression(*expression, term_path + ".expression", text);
    }
    if (const toml::node* multiplier = Find(fields, "multiplier")) {
      const std::string text = String(*multiplier, term_path + ".multiplier");
      term.multiplier_result = CompileExpression(*multiplier, term_path + ".multiplier", text);
    }
    terms.push_back(term);
  }
  return terms;
}

namespace {

Dimension Dim(int length, int mass, int time, int angle = 0) {
  Dimension d;
  d.length = length, d.mass = mass, d.time = time, d.angle = angle;
  return d;
}

Unit SystemUnit(const Dimension& dimension, UnitSystem system) {
  Unit unit;
  unit.text = SystemUnitText(dimension, system);
  unit.dimension = dimension;
  // One system unit is worth 1 in its own system; the other factor is not
  // needed (models compute in one system).
  unit.english_factor = unit.si_factor = 1.0;
  return unit;
}

}  // namespace

void AircraftLoader::Load(AircraftDefinition* d, ModelInfo* info) {
  toml::table root;
  try {
    root = toml::parse(text_, file_);
  } catch (const toml::parse_error& e) {
    Fail(At(e.source().begin), fmt::format("TOML syntax error: {}", e.description()));
  }
  const SourceLocation top{file_, 1, 1};
  const Fields sections = Entries(root, "",
                                  {"aircraft", "initial", "mass", "geometry", "environment",
                                   "controls", "engine", "variables", "tables", "aerodynamics"});
  auto section = [&](const std::string& name, const std::vector<std::string>& known,
                     bool required) -> std::pair<Fields, SourceLocation> {
    const toml::node* node = Find(sections, name);
    if (!node) {
      if (required) Fail(top, fmt::format("[{}]: missing required section", name));
      return {{}, top};
    }
    return {Entries(AsTable(*node, name), name, known), KeyOf(*node)};
  };

  // [aircraft]
  const auto [aircraft, aircraft_at] =
      section("aircraft", {"name", "description", "form", "units", "interpolation"}, true);
  {
    const std::string system =
        String(Required(aircraft, "aircraft", "units", aircraft_at), "aircraft.units");
    auto parsed = UnitSystemFromString(system);
    if (!parsed) {
      Fail(At(*Find(aircraft, "units")),
           fmt::format("aircraft.units: '{}' is not a unit system (english, si){}", system,
                       DidYouMean(system, {"english", "si"})));
    }
    units_ = *parsed;
    d->units = units_;
    const std::string file_name = std::filesystem::path(file_).filename().string();
    info->name =
        Find(aircraft, "name") ? String(*Find(aircraft, "name"), "aircraft.name") : file_name;
    info->description = Find(aircraft, "description")
                            ? String(*Find(aircraft, "description"), "aircraft.description")
                            : "aircraft file";
    if (const toml::node* form = Find(aircraft, "form")) {
      const std::string text = String(*form, "aircraft.form");
      auto parsed_form = AircraftFormFromString(text);
      const std::vector<std::string> forms = {"full", "flight", "longitudinal", "roll_coupling",
                                              "roll_coupling_gravity"};
      if (!parsed_form) {
        Fail(At(*form), fmt::format("aircraft.form: '{}' is not a form{} (known: {})", text,
                                    DidYouMean(text, forms), Join(forms)));
      }
      d->form = *parsed_form;
    }
    if (options_.form) d->form = *options_.form;
    if (const toml::node* i = Find(aircraft, "interpolation")) {
      const std::string text = String(*i, "aircraft.interpolation");
      auto parsed_interpolation = InterpolationFromString(text);
      if (!parsed_interpolation) {
        Fail(At(*i), fmt::format("aircraft.interpolation: '{}' is not an interpolation (linear, "
                                 "spline)",
                                 text));
      }
      default_interpolation_ = *parsed_interpolation;
    }
  }
  const UnitSystem sys = units_;
  const Dimension length = Dim(1, 0, 0), speed = Dim(1, 0, -1), angle = Dim(0, 0, 0, 1);
  const Dimension rate = Dim(0, 0, -1, 1), mass_dimension = Dim(0, 1, 0);
  const Dimension inertia = Dim(2, 1, 0), force = Dim(1, 1, -2);

  // [geometry]
  const auto [geometry, geometry_at] =
      section("geometry", {"S", "b", "cbar", "xcg_ref", "description"}, true);
  d->wing_area =
      Quantity(Required(geometry, "geometry", "S", geometry_at), "geometry.S", Dim(2, 0, 0));
  d->span = Quantity(Required(geometry, "geometry", "b", geometry_at), "geometry.b", length);
  d->chord = Quantity(Required(geometry, "geometry", "cbar", geometry_at), "geometry.cbar", length);
  if (const toml::node* ref = Find(geometry, "xcg_ref")) {
    d->reference_cg = Number(*ref, "geometry.xcg_ref");
  }

  // [mass]
  const auto [mass, mass_at] =
      section("mass", {"mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "xcg"}, true);
  auto mass_value = [&](const char* key, const Dimension& dim, bool required) {
    const toml::node* node = Find(mass, key);
    if (!node) {
      if (required) Required(mass, "mass", key, mass_at);
      return 0.0;
    }
    return Quantity(*node, fmt::format("mass.{}", key), dim);
  };
  const double mass_slug = mass_value("mass", mass_dimension, true);
  const double ixx = mass_value("Ixx", inertia, true), iyy = mass_value("Iyy", inertia, true);
  const double izz = mass_value("Izz", inertia, true), ixy = mass_value("Ixy", inertia, false);
  const double ixz = mass_value("Ixz", inertia, false), iyz = mass_value("Iyz", inertia, false);
  const double xcg =
      Find(mass, "xcg") ? Number(*Find(mass, "xcg"), "mass.xcg") : d->reference_cg.value_or(0.0);

  // [environment]
  const auto [environment, environment_at] =
      section("environment", {"atmosphere", "gravity"}, true);
  {
    const toml::node& a = Required(environment, "environment", "atmosphere", environment_at);
    const std::string text = String(a, "environment.atmosphere");
    if (text == "stevens_lewis") {
      d->atmosphere = AtmosphereModel::kStevensLewis;
    } else if (text == "isa") {
      d->atmosphere = AtmosphereModel::kIsa;
    } else {
      Fail(At(a), fmt::format("environment.atmosphere: '{}' is not an atmosphere{} (known: "
                              "stevens_lewis, isa)",
                              text, DidYouMean(text, {"stevens_lewis", "isa"})));
    }
  }
  const double gravity = Quantity(Required(environment, "environment", "gravity", environment_at),
                                  "environment.gravity", Dim(1, 0, -2));

  // [controls]: parameters (and increments d_NAME as inputs).
  const auto [controls, controls_at] = section("controls", {}, true);
  std::vector<Symbol> control_symbols;
  std::vector<Unit> control_units;
  for (const auto& [name, node] : controls) {
    const std::string path = "controls." + name;
    if (!IsIdentifier(name) || IsReservedName(name)) {
      Fail(KeyOf(*node),
           fmt::format("{}: '{}' cannot be a name (identifier, not a function)", path, name));
    }
    const Fields fields = Entries(AsTable(*node, path), path, {"unit", "value", "description"});
    const Unit unit = UnitOf(Required(fields, path, "unit", KeyOf(*node)), path + ".unit");
    Symbol symbol{name, unit.text, "", 0.0};
    if (const toml::node* v = Find(fields, "value"))
      symbol.value = QuantityIn(*v, path + ".value", unit);
    if (const toml::node* t = Find(fields, "description")) {
      symbol.description = String(*t, path + ".description");
    }
    control_symbols.push_back(symbol);
    control_units.push_back(unit);
  }
  if (control_symbols.empty()) Fail(controls_at, "controls: at least one control");
  d->control_count = static_cast<int>(control_symbols.size());

  // The variables the build-ups see.
  auto add_variable = [&](const std::string& name, int index, const Unit& unit) {
    variables_[name] = {index, unit};
    variable_names_.push_back(name);
  };
  add_variable("V", kSpeed, SystemUnit(speed, sys));
  add_variable("alpha", kAlpha, SystemUnit(angle, sys));
  add_variable("beta", kBeta, SystemUnit(angle, sys));
  add_variable("phi", kPhi, SystemUnit(angle, sys));
  add_variable("theta", kTheta, SystemUnit(angle, sys));
  add_variable("p", kRollRate, SystemUnit(rate, sys));
  add_variable("q", kPitchRate, SystemUnit(rate, sys));
  add_variable("r", kYawRate, SystemUnit(rate, sys));
  add_variable("altitude", kAltitude, SystemUnit(length, sys));
  add_variable("mach", kMach, SystemUnit({}, sys));
  add_variable("qbar", kDynamicPressure, SystemUnit(Dim(-1, 1, -2), sys));
  add_variable("rho", kDensity, SystemUnit(Dim(-3, 1, 0), sys));
  add_variable("xcg", kXcg, SystemUnit({}, sys));
  add_variable("S", kWingArea, SystemUnit(Dim(2, 0, 0), sys));
  add_variable("b", kSpan, SystemUnit(length, sys));
  add_variable("cbar", kChord, SystemUnit(length, sys));
  add_variable("xcg_ref", kReferenceCg, SystemUnit({}, sys));
  add_variable("g", kGravity, SystemUnit(Dim(1, 0, -2), sys));
  for (int k = 0; k < d->control_count; ++k) {
    if (variables_.count(control_symbols[k].name)) {
      Fail(KeyOf(*controls[k].second),
           fmt::format("controls.{}: '{}' is already a variable", control_symbols[k].name,
                       control_symbols[k].name));
    }
    add_variable(control_symbols[k].name, kBaseVariableCount + k, control_units[k]);
  }

  // [engine] (the power variable exists with the Stevens & Lewis engine).
  const auto [engine, engine_at] =
      section("engine",
              {"type", "throttle", "idle", "military", "maximum", "gearing", "thrust",
               "angular_momentum", "thrust_pitch", "thrust_yaw", "nozzle_arm", "description"},
              false);
  double engine_momentum = 0, thrust_pitch = 0, thrust_yaw = 0, nozzle_arm = 0;
  if (!engine.empty()) {
    const toml::node& type_node = Required(engine, "engine", "type", engine_at);
    const std::string type = String(type_node, "engine.type");
    const std::vector<std::string> types = {"none", "stevens_lewis", "table"};
    if (type == "none") {
      d->engine = EngineType::kNone;
    } else if (type == "stevens_lewis") {
      d->engine = EngineType::kStevensLewis;
    } else if (type == "table") {
      d->engine = EngineType::kTable;
    } else {
      Fail(At(type_node), fmt::format("engine.type: '{}' is not an engine type{} (known: {})", type,
                                      DidYouMean(type, types), Join(types)));
    }
    if (const toml::node* h = Find(engine, "angular_momentum")) {
      engine_momentum = Quantity(*h, "engine.angular_momentum", Dim(2, 1, -1));
    }
    if (const toml::node* a = Find(engine, "thrust_pitch")) {
      thrust_pitch = Quantity(*a, "engine.thrust_pitch", angle);
    }
    if (const toml::node* a = Find(engine, "thrust_yaw")) {
      thrust_yaw = Quantity(*a, "engine.thrust_yaw", angle);
    }
    if (const toml::node* a = Find(engine, "nozzle_arm")) {
      nozzle_arm = Quantity(*a, "engine.nozzle_arm", length);
    }
    if (d->engine != EngineType::kNone) {
      const std::string throttle = Find(engine, "throttle")
                                       ? String(*Find(engine, "throttle"), "engine.throttle")
                                       : std::string("throttle");
      for (int k = 0; k < d->control_count; ++k) {
        if (control_symbols[k].name == throttle) d->throttle_control = k;
      }
      if (d->throttle_control < 0) {
        std::vector<std::string> names;
        for (const auto& s : control_symbols) names.push_back(s.name);
        Fail(Find(engine, "throttle") ? At(*Find(engine, "throttle")) : engine_at,
             fmt::format("engine.throttle: no control '{}'{} (controls: {})", throttle,
                         DidYouMean(throttle, names), Join(names)));
      }
    }
    if (d->engine == EngineType::kStevensLewis) {
      add_variable("power", kPower, SystemUnit({}, sys));
      const toml::node& gearing = Required(engine, "engine", "gearing", engine_at);
      const Fields g = Entries(AsTable(gearing, "engine.gearing"), "engine.gearing",
                               {"breakpoint", "below", "above"});
      d->gearing_breakpoint = Number(Required(g, "engine.gearing", "breakpoint", At(gearing)),
                                     "engine.gearing.breakpoint");
      d->gearing_below =
          Numbers(Required(g, "engine.gearing", "below", At(gearing)), "engine.gearing.below");
      d->gearing_above =
          Numbers(Required(g, "engine.gearing", "above", At(gearing)), "engine.gearing.above");
      for (const auto* c : {&d->gearing_below, &d->gearing_above}) {
        if (c->empty()) Fail(At(gearing), "engine.gearing: polynomial coefficients are empty");
      }
    }
  }

  // [variables]: expressions of the variables above (and of earlier ones).
  const auto [user_variables, variables_at] = section("variables", {}, false);
  const int first_user = kBaseVariableCount + d->control_count;
  for (const auto& [name, node] : user_variables) {
    const std::string path = "variables." + name;
    if (!IsIdentifier(name) || IsReservedName(name)) {
      Fail(KeyOf(*node),
           fmt::format("{}: '{}' cannot be a name (identifier, not a function)", path, name));
    }
    if (variables_.count(name)) {
      Fail(KeyOf(*node), fmt::format("{}: '{}' is already a variable", path, name),
           static_cast<int>(name.size()));
    }
    const toml::node* expression = node;
    Unit unit = *ParseUnit("1", nullptr);
    std::string expression_path = path;
    if (node->is_table()) {
      const Fields fields = Entries(*node->as_table(), path, {"expression", "unit", "description"});
      expression = &Required(fields, path, "expression", KeyOf(*node));
      expression_path = path + ".expression";
      if (const toml::node* u = Find(fields, "unit")) unit = UnitOf(*u, path + ".unit");
    }
    const int result =
        CompileExpression(*expression, expression_path, String(*expression, expression_path));
    VariableInfo variable{first_user + d->variable_count, unit, results_[result]};
    variables_[name] = variable;
    variable_names_.push_back(name);
    ++d->variable_count;
  }

  // [tables]
  if (const toml::node* tables = Find(sections, "tables")) {
    for (const auto& [name, node] : Entries(AsTable(*tables, "tables"), "tables", {})) {
      if (!IsIdentifier(name)) {
        Fail(KeyOf(*node), fmt::format("tables.{}: '{}' is not a name", name, name));
      }
      LoadTable(name, *node, d);
    }
  }

  // [engine] tables, now that the tables exist.
  if (d->engine == EngineType::kStevensLewis) {
    for (auto [key, index] :
         {std::pair{"idle", &d->idle_table}, std::pair{"military", &d->military_table},
          std::pair{"maximum", &d->maximum_table}}) {
      const std::string path = fmt::format("engine.{}", key);
      const toml::node& node = Required(engine, "engine", key, engine_at);
      const std::string name = String(node, path);
      auto it = table_index_.find(name);
      if (it == table_index_.end()) {
        Fail(At(node),
             fmt::format("{}: unknown table '{}'{} (tables: {})", path, name,
                         DidYouMean(name, table_names_), Join(table_names_)),
             static_cast<int>(name.size()) + 2);
      }
      if (!(table_dimension_[it->second] == force)) {
        Fail(At(node), fmt::format("{}: table '{}' holds a {}, thrust is a force", path, name,
                                   table_dimension_[it->second].ToString()));
      }
      *index = it->second;
    }
  } else if (d->engine == EngineType::kTable) {
    d->thrust_terms =
        LoadTerms(Required(engine, "engine", "thrust", engine_at), "engine.thrust", true, force);
  }

  // [aerodynamics]
  const auto [aerodynamics, aerodynamics_at] = section(
      "aerodynamics", std::vector<std::string>(kCoefficientNames, kCoefficientNames + 6), true);
  for (int c = 0; c < kCoefficientCount; ++c) {
    if (const toml::node* node = Find(aerodynamics, kCoefficientNames[c])) {
      d->coefficients[c] = LoadTerms(*node, fmt::format("aerodynamics.{}", kCoefficientNames[c]),
                                     false, Dimension{});
    }
  }
  for (int32_t slot : results_) builder_.AddResult(slot);
  d->tape = builder_.Finish();

  // [initial]: the default state (V is needed: the equations divide by it).
  const auto [initial, initial_at] = section(
      "initial", {"V", "alpha", "beta", "phi", "theta", "p", "q", "r", "altitude", "power"}, true);
  auto initial_value = [&](const char* key, const Dimension& dim) {
    const toml::node* node = Find(initial, key);
    return node ? Quantity(*node, fmt::format("initial.{}", key), dim) : 0.0;
  };
  Required(initial, "initial", "V", initial_at);
  const double v0 = initial_value("V", speed);
  const double altitude0 = initial_value("altitude", length);

  // The model's symbols: the F-16 built-ins' lists.
  info->source = file_;
  const Symbol v{"V", SystemUnitText(speed, sys), "true airspeed", v0};
  const Symbol alpha{"alpha", "rad", "angle of attack", initial_value("alpha", angle)};
  const Symbol beta{"beta", "rad", "sideslip angle", initial_value("beta", angle)};
  const Symbol phi{"phi", "rad", "roll angle", initial_value("phi", angle)};
  const Symbol theta{"theta", "rad", "pitch angle", initial_value("theta", angle)};
  const Symbol p{"p", "rad/s", "roll rate (body x)", initial_value("p", rate)};
  const Symbol q{"q", "rad/s", "pitch rate (body y)", initial_value("q", rate)};
  const Symbol r{"r", "rad/s", "yaw rate (body z)", initial_value("r", rate)};
  const std::string length_unit = SystemUnitText(length, sys);
  const Symbol altitude_parameter{"altitude", length_unit, "altitude (held fixed: air data only)",
                                  altitude0};
  switch (d->form) {
    case AircraftForm::kFull:
      info->states = {v,
                      alpha,
                      beta,
                      phi,
                      theta,
                      {"psi", "rad", "heading angle", 0.0},
                      p,
                      q,
                      r,
                      {"north", length_unit, "north position", 0.0},
                      {"east", length_unit, "east position", 0.0},
                      {"altitude", length_unit, "altitude (positive up)", altitude0}};
      if (d->engine == EngineType::kStevensLewis) {
        info->states.push_back(
            {"power", "percent", "engine power level (0..100)", initial_value("power", {})});
      }
      break;
    case AircraftForm::kFlight:
      info->states = {v, alpha, beta, phi, theta, p, q, r};
      break;
    case AircraftForm::kLongitudinal:
      info->states = {v, alpha, theta, q};
      break;
    case AircraftForm::kRollCoupling:
      info->states = {alpha, beta, p, q, r};
      break;
    case AircraftForm::kRollCouplingWithGravity:
      info->states = {alpha, beta, p, q, r, phi, theta};
      break;
  }
  info->parameters = control_symbols;
  const std::string inertia_unit = SystemUnitText(inertia, sys);
  std::vector<Symbol> common = {
      {"xcg", "1", "centre-of-mass position, fraction of cbar", xcg},
      {"mass", SystemUnitText(mass_dimension, sys), "mass", mass_slug},
      {"Ixx", inertia_unit, "roll moment of inertia", ixx},
      {"Iyy", inertia_unit, "pitch moment of inertia", iyy},
      {"Izz", inertia_unit, "yaw moment of inertia", izz},
      {"Ixz", inertia_unit, "product of inertia int x z dm", ixz},
      {"Ixy", inertia_unit, "product of inertia int x y dm", ixy},
      {"Iyz", inertia_unit, "product of inertia int y z dm", iyz},
      {"engine_momentum", SystemUnitText(Dim(2, 1, -1), sys),
       "engine angular momentum along +x body", engine_momentum},
      {"tv_pitch", "rad", "thrust-vector pitch angle", thrust_pitch},
      {"tv_yaw", "rad", "thrust-vector yaw angle", thrust_yaw},
      {"nozzle_arm", length_unit, "distance of the thrust point behind the c.g.", nozzle_arm},
      {"g", SystemUnitText(Dim(1, 0, -2), sys), "gravitational acceleration", gravity}};
  info->parameters.insert(info->parameters.end(), common.begin(), common.end());
  if (d->form == AircraftForm::kFlight || d->form == AircraftForm::kLongitudinal) {
    info->parameters.push_back(altitude_parameter);
  }
  if (d->form == AircraftForm::kRollCoupling || d->form == AircraftForm::kRollCouplingWithGravity) {
    info->parameters.push_back({"V", SystemUnitText(speed, sys), "true airspeed (held fixed)", v0});
    info->parameters.push_back(altitude_parameter);
  }
  for (const Symbol& control : control_symbols) {
    info->inputs.push_back(
        {"d_" + control.name, control.unit, control.name + " increment (feedback)", 0.0});
  }
  info->description += fmt::format(" ({} form, {} units)", ToString(d->form), ToString(sys));
  for (const Symbol& s : info->states) {
    d->equation_text.push_back(
        s.name + "' = six-degree-of-freedom rigid body (rigid_body.hpp) with the build-ups of " +
        file_);
  }
  (void)force;
}

// ---- evaluation -----------------------------------------------------------

namespace {

template <class T>
T Polynomial(const std::vector<double>& c, const T& x) {
  T sum(c.back());
  for (size_t k = c.size() - 1; k-- > 0;) sum = sum * x + c[k];
  return sum;
}

// The 1976 standard atmosphere (troposphere and lower stratosphere, to
// 20 km), SI: speed m/s, altitude m.
template <class T>
AirData<T> StandardAtmosphere(const T& speed, const T& altitude) {
  using std::exp, std::pow, std::sqrt;
  constexpr double kGasConstant = 287.05287, kG0 = 9.80665, kLapse = 0.0065;
  T temperature, pressure;
  if (BaseValue(altitude) < 11000.0) {
    temperature = 288.15 - kLapse * altitude;
    pressure = 101325.0 * pow(temperature * (1.0 / 288.15), kG0 / (kLapse * kGasConstant));
  } else {
    temperature = T(216.65);
    pressure = 22632.06 * exp(-kG0 / (kGasConstant * 216.65) * (altitude - 11000.0));
  }
  const T density = pressure / (kGasConstant * temperature);
  return {density, temperature, speed / sqrt(1.4 * kGasConstant * temperature),
          0.5 * density * speed * speed, pressure};
}

}  // namespace

AircraftModel::AircraftModel(std::shared_ptr<const AircraftDefinition> definition, ModelInfo info)
    : definition_(std::move(definition)), info_(std::move(info)) {}

std::shared_ptr<AircraftModel> AircraftModel::LoadString(const std::string& text,
                                                         const std::string& source_name,
                                                         const std::string& base_directory,
                                                         const AircraftFileOptions& options) {
  auto definition = std::make_shared<AircraftDefinition>();
  ModelInfo info;
  AircraftLoader loader(text, source_name, base_directory, options);
  loader.Load(definition.get(), &info);
  return std::shared_ptr<AircraftModel>(new AircraftModel(definition, std::move(info)));
}

std::shared_ptr<AircraftModel> AircraftModel::LoadFile(const std::string& path,
                                                       const AircraftFileOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the aircraft file");
  RecordInputFile(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string directory = std::filesystem::path(path).parent_path().string();
  return LoadString(buffer.str(), path, directory.empty() ? "." : directory, options);
}

AircraftForm AircraftModel::form() const { return definition_->form; }
UnitSystem AircraftModel::unit_system() const { return definition_->units; }
std::vector<const GriddedTable*> AircraftModel::Tables() const {
  std::vector<const GriddedTable*> out;
  for (const TableUse& t : definition_->tables) out.push_back(&t.table);
  return out;
}
std::vector<std::string> AircraftModel::EquationText() const { return definition_->equation_text; }

template <class T>
void AircraftModel::Rhs(const T* x, const T* par, const T* u, T* f) const {
  const AircraftDefinition& d = *definition_;
  const T zero(0.0);
  const int controls = d.control_count;
  const T* common = par + controls;
  const int extra = controls + kCommonParameterCount;
  T altitude = zero, power = zero;
  const MotionVariables<T> motion = UnpackMotion(d.form, x, par + extra, &altitude);
  const auto& [speed, alpha, beta, phi, theta, psi, p, q, r] = motion;
  const size_t environment_size = d.environment_size();
  const size_t program_size = d.tape.code().size();
  T* environment = TapeScratch<T, AircraftModel>(environment_size + program_size + d.tables.size());
  T* program = environment + environment_size;
  T* table_value = program + program_size;
  for (int k = 0; k < controls; ++k) environment[kBaseVariableCount + k] = par[k] + u[k];

  T commanded_power = zero;
  const bool power_state = d.form == AircraftForm::kFull && d.engine == EngineType::kStevensLewis;
  if (d.engine == EngineType::kStevensLewis) {
    const T& throttle = environment[kBaseVariableCount + d.throttle_control];
    commanded_power = BaseValue(throttle) <= d.gearing_breakpoint
                          ? Polynomial(d.gearing_below, throttle)
                          : Polynomial(d.gearing_above, throttle);
    power = power_state ? x[12] : commanded_power;  // else the engine is in steady state
  }

  AirData<T> air;
  if (d.atmosphere == AtmosphereModel::kStevensLewis) {
    if (d.units == UnitSystem::kEnglish) {
      air = StevensLewisAtmosphere(speed, altitude);
    } else {
      air = StevensLewisAtmosphere(speed * (1.0 / kFoot), altitude * (1.0 / kFoot));
      air.density = air.density * kSlugPerCubicFootInSi;
      air.dynamic_pressure = air.dynamic_pressure * kPsfInSi;
    }
  } else {
    if (d.units == UnitSystem::kSi) {
      air = StandardAtmosphere(speed, altitude);
    } else {
      air = StandardAtmosphere(speed * kFoot, altitude * kFoot);
      air.density = air.density * (1.0 / kSlugPerCubicFootInSi);
      air.dynamic_pressure = air.dynamic_pressure * (1.0 / kPsfInSi);
    }
  }
  environment[kSpeed] = speed, environment[kAlpha] = alpha, environment[kBeta] = beta;
  environment[kPhi] = phi, environment[kTheta] = theta;
  environment[kRollRate] = p, environment[kPitchRate] = q, environment[kYawRate] = r;
  environment[kAltitude] = altitude, environment[kMach] = air.mach;
  environment[kDynamicPressure] = air.dynamic_pressure, environment[kDensity] = air.density;
  environment[kPower] = power, environment[kXcg] = common[kParameterXcg];
  environment[kWingArea] = T(d.wing_area), environment[kSpan] = T(d.span);
  environment[kChord] = T(d.chord), environment[kReferenceCg] = T(d.reference_cg.value_or(0.0));
  environment[kGravity] = common[kParameterGravity];

  d.tape.Run(environment, environment, environment, program);
  const std::vector<int32_t>& results = d.tape.results();
  const int first_user = kBaseVariableCount + controls;
  for (int k = 0; k < d.variable_count; ++k) environment[first_user + k] = program[results[k]];
  for (size_t t = 0; t < d.tables.size(); ++t) {
    const TableUse& use = d.tables[t];
    std::array<T, GriddedTable::kMaxAxes> coords;
    for (size_t a = 0; a < use.variable.size(); ++a) {
      coords[a] = use.scale[a] == 1.0 ? environment[use.variable[a]]
                                      : environment[use.variable[a]] * use.scale[a];
    }
    table_value[t] = use.table.Evaluate(coords.data());
  }
  auto sum = [&](const std::vector<Term>& terms) {
    T total = zero;
    for (size_t k = 0; k < terms.size(); ++k) {
      const Term& term = terms[k];
      T value = term.table >= 0 ? table_value[term.table] : program[results[term.value_result]];
      if (term.multiplier_result >= 0) value = value * program[results[term.multiplier_result]];
      total = k == 0 ? value : total + value;
    }
    return total;
  };
  T c[kCoefficientCount];
  for (int k = 0; k < kCoefficientCount; ++k) c[k] = sum(d.coefficients[k]);
  if (d.reference_cg) {
    // Moments about the c.g. from moments about the reference point (on the
    // body x axis, xcg and xcg_ref in fractions of cbar, positive aft):
    // M_cg = M_ref + (r_ref - r_cg) x F.
    const T shift = *d.reference_cg - common[kParameterXcg];
    c[4] = c[4] + c[2] * shift;
    c[5] = c[5] - c[1] * shift * (d.chord / d.span);
  }

  T thrust = zero;
  if (d.engine == EngineType::kStevensLewis) {
    // The book's THRUST: idle-military below 50 % power, military-maximum
    // above.
    const T idle = table_value[d.idle_table], mil = table_value[d.military_table];
    if (BaseValue(power) < 50.0) {
      thrust = idle + (mil - idle) * (0.02 * power);
    } else {
      const T max = table_value[d.maximum_table];
      thrust = mil + (max - mil) * (0.02 * (power - 50.0));
    }
  } else if (d.engine == EngineType::kTable) {
    thrust = sum(d.thrust_terms);
  }

  const T qs = air.dynamic_pressure * d.wing_area;
  const T ct = cos(common[kParameterThrustPitch]);
  const Vec3<T> thrust_force = {thrust * ct * cos(common[kParameterThrustYaw]),
                                thrust * ct * sin(common[kParameterThrustYaw]),
                                thrust * sin(common[kParameterThrustPitch])};
  const Vec3<T> arm = {-common[kParameterNozzleArm], zero, zero};
  const Vec3<T> thrust_moment = Cross(arm, thrust_force);
  RigidBodyLoads<T> loads;
  loads.mass = common[kParameterMass];
  loads.inertia = {common[kParameterIxx], common[kParameterIyy], common[kParameterIzz],
                   common[kParameterIxy], common[kParameterIxz], common[kParameterIyz]};
  loads.force = {qs * c[0] + thrust_force[0], qs * c[1] + thrust_force[1],
                 qs * c[2] + thrust_force[2]};
  loads.moment = {qs * d.span * c[3] + thrust_moment[0], qs * d.chord * c[4] + thrust_moment[1],
                  qs * d.span * c[5] + thrust_moment[2]};
  loads.rotor_momentum = {common[kParameterEngineMomentum], zero, zero};
  loads.gravity = common[kParameterGravity];

  MotionRates(d.form, motion, loads, f);
  if (power_state) f[12] = F16PowerRate(power, commanded_power);
}

bool IsAircraftFile(const std::string& path) {
  if (path.ends_with(".aircraft.toml")) return true;
  std::ifstream in(path);
  if (in) RecordInputFile(path);
  for (std::string line; std::getline(in, line);) {
    const size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    const size_t b = line.find_last_not_of(" \t\r");
    if (line.substr(a, b - a + 1) == "[aircraft]") return true;
  }
  return false;
}

template class GenericModel<AircraftModel>;

}  // namespace bifctl
