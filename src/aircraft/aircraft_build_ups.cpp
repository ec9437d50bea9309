#include "bifctl/aircraft/aircraft_build_ups.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include "bifctl/aircraft/csv_grid.hpp"
#include "bifctl/model/expression.hpp"
#include "bifctl/model/input_file.hpp"

namespace bifctl {

using aircraft_file::TableUse;
using aircraft_file::Term;

BuildUpCompiler::BuildUpCompiler(AircraftDocument* document, const AircraftFileOptions& options,
                                 std::string base_directory)
    : doc_(*document), options_(options), base_directory_(std::move(base_directory)) {}

void BuildUpCompiler::AddVariable(const std::string& name, int environment_index,
                                  const Unit& unit) {
  variables_[name] = {environment_index, unit};
  variable_names_.push_back(name);
}

void BuildUpCompiler::UnknownVariable(const toml::node& node, size_t offset,
                                      const std::string& path, const std::string& name) const {
  doc_.FailInString(node, offset, name.size(),
                    fmt::format("{}: unknown variable '{}'{} (known: {})", path, Abbreviate(name),
                                DidYouMean(name, variable_names_), Join(variable_names_)));
}

int BuildUpCompiler::CompileExpression(const toml::node& node, const std::string& path,
                                       const std::string& text) {
  std::unique_ptr<Expression> expression;
  try {
    expression = ParseExpression(text);
  } catch (const ExpressionError& e) {
    doc_.FailInString(node, e.offset, e.length, fmt::format("{}: {}", path, e.what()));
  }
  const int32_t slot = builder_.Compile(*expression, [&](const Expression& symbol) -> SymbolRef {
    auto it = variables_.find(symbol.name);
    if (it == variables_.end()) UnknownVariable(node, symbol.offset, path, symbol.name);
    // [variables] are slots of this program; the rest are read from the
    // environment.
    if (it->second.slot >= 0) return {SymbolRef::Kind::kSlot, it->second.slot};
    const int index = it->second.environment_index;
    return {SymbolRef::Kind::kState, index};
  });
  results_.push_back(slot);
  return static_cast<int>(results_.size()) - 1;
}

int BuildUpCompiler::LoadVariables(const AircraftDocument::Fields& entries, int first_index) {
  int count = 0;
  for (const auto& [name, node] : entries) {
    const std::string path = "variables." + name;
    if (!IsIdentifier(name) || IsReservedName(name)) {
      doc_.Fail(doc_.KeyOf(*node), fmt::format("{}: '{}' cannot be a name (identifier, not a "
                                               "function)",
                                               Abbreviate(path), Abbreviate(name)));
    }
    if (variables_.count(name)) {
      doc_.Fail(doc_.KeyOf(*node), fmt::format("{}: '{}' is already a variable", path, name),
                static_cast<int>(name.size()));
    }
    const toml::node* expression = node;
    Unit unit = *ParseUnit("1", nullptr);
    std::string expression_path = path;
    if (node->is_table()) {
      const AircraftDocument::Fields fields =
          doc_.Entries(*node->as_table(), path, {"expression", "unit", "description"});
      expression = &doc_.Required(fields, path, "expression", doc_.KeyOf(*node));
      expression_path = path + ".expression";
      if (const toml::node* u = AircraftDocument::Find(fields, "unit")) {
        unit = doc_.UnitOf(*u, path + ".unit");
      }
    }
    const int result =
        CompileExpression(*expression, expression_path, doc_.String(*expression, expression_path));
    variables_[name] = {first_index + count, unit, results_[result]};
    variable_names_.push_back(name);
    ++count;
  }
  return count;
}

int BuildUpCompiler::FindTable(const toml::node& name_node, const std::string& path,
                               const Dimension& dimension, const std::string& need) const {
  const std::string name = doc_.String(name_node, path);
  auto it = table_index_.find(name);
  if (it == table_index_.end()) {
    doc_.Fail(doc_.At(name_node),
              fmt::format("{}: unknown table '{}'{} (tables: {})", path, Abbreviate(name),
                          DidYouMean(name, table_names_), Join(table_names_)),
              static_cast<int>(name.size()) + 2);
  }
  if (!(table_dimension_[it->second] == dimension)) {
    doc_.Fail(doc_.At(name_node), fmt::format("{}: table '{}' holds a {} ({}), {}", path, name,
                                              table_dimension_[it->second].ToString(),
                                              table_unit_text_[it->second], need));
  }
  return it->second;
}

Tape BuildUpCompiler::Finish() {
  for (int32_t slot : results_) builder_.AddResult(slot);
  return builder_.Finish();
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

void BuildUpCompiler::LoadTable(const std::string& name, const toml::node& node,
                                AircraftDefinition* d) {
  const std::string path = "tables." + name;
  const toml::table& table = doc_.AsTable(node, path);
  const AircraftDocument::Fields fields = doc_.Entries(
      table, path, {"axes", "values", "csv", "column", "unit", "interpolation", "description"});
  const SourceLocation where = doc_.KeyOf(node);
  const toml::node& axes_node = doc_.Required(fields, path, "axes", where);
  if (!axes_node.is_array() || axes_node.as_array()->empty() ||
      axes_node.as_array()->size() > GriddedTable::kMaxAxes) {
    doc_.Fail(doc_.At(axes_node), fmt::format("{}.axes: expected an array of 1 to {} axis tables",
                                              path, GriddedTable::kMaxAxes));
  }
  const Unit value_unit = doc_.Find(fields, "unit")
                              ? doc_.UnitOf(*doc_.Find(fields, "unit"), path + ".unit")
                              : *ParseUnit("1", nullptr);
  Interpolation interpolation = default_interpolation_;
  if (const toml::node* i = doc_.Find(fields, "interpolation")) {
    const std::string text = doc_.String(*i, path + ".interpolation");
    auto parsed = InterpolationFromString(text);
    if (!parsed) {
      doc_.Fail(doc_.At(*i),
                fmt::format("{}.interpolation: '{}' is not an interpolation (linear, spline)", path,
                            text));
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
    const toml::table& axis_table = doc_.AsTable(axis_node, axis_path);
    const AircraftDocument::Fields axis_fields =
        doc_.Entries(axis_table, axis_path, {"variable", "unit", "breakpoints", "mirror"});
    const toml::node& variable_node =
        doc_.Required(axis_fields, axis_path, "variable", doc_.At(axis_node));
    const std::string variable = doc_.String(variable_node, axis_path + ".variable");
    auto it = variables_.find(variable);
    if (it == variables_.end())
      UnknownVariable(variable_node, 0, axis_path + ".variable", variable);
    Unit axis_unit = *ParseUnit("1", nullptr);
    const toml::node* unit_node = doc_.Find(axis_fields, "unit");
    if (unit_node) axis_unit = doc_.UnitOf(*unit_node, axis_path + ".unit");
    if (!(axis_unit.dimension == it->second.unit.dimension)) {
      doc_.Fail(unit_node ? doc_.At(*unit_node) : doc_.At(axis_node),
                fmt::format("{}.unit: '{}' is a {}, but variable '{}' is a {} (unit {})", axis_path,
                            axis_unit.text, axis_unit.dimension.ToString(), variable,
                            it->second.unit.dimension.ToString(), it->second.unit.text));
    }
    const double from = it->second.unit.InSystem(doc_.units()),
                 to = axis_unit.InSystem(doc_.units());
    use.variable.push_back(it->second.environment_index);
    use.scale.push_back(from == to ? 1.0 : from / to);
    TableAxis axis{variable, axis_unit.text, {}};
    const toml::node* breakpoints = doc_.Find(axis_fields, "breakpoints");
    breakpoint_nodes.push_back(breakpoints);
    if (breakpoints) axis.breakpoints = doc_.Numbers(*breakpoints, axis_path + ".breakpoints");
    if (const toml::node* m = doc_.Find(axis_fields, "mirror")) {
      const std::string kind = doc_.String(*m, axis_path + ".mirror");
      if (kind != "odd" && kind != "even") {
        doc_.Fail(doc_.At(*m),
                  fmt::format("{}.mirror: '{}' must be \"odd\" or \"even\"", axis_path, kind));
      }
      mirrors.push_back({k, kind == "odd"});
    }
    axes.push_back(std::move(axis));
    ++k;
  }

  std::vector<double> values;
  const toml::node* csv = doc_.Find(fields, "csv");
  const toml::node* inline_values = doc_.Find(fields, "values");
  if ((csv != nullptr) == (inline_values != nullptr)) {
    doc_.Fail(
        where,
        fmt::format("{}: give either 'values' (with breakpoints on every axis) or 'csv'", path));
  }
  if (csv) {
    const std::string relative = doc_.String(*csv, path + ".csv");
    const std::filesystem::path file = std::filesystem::path(base_directory_) / relative;
    std::string csv_text;
    try {
      csv_text = ReadInputFile(file.string(), "table file");
    } catch (const InputError& e) {
      doc_.Fail(
          doc_.At(*csv),
          fmt::format("{}.csv: cannot read '{}' (resolved to '{}'): {}", path, Abbreviate(relative),
                      Abbreviate(file.lexically_normal().string()), e.reason()),
          static_cast<int>(relative.size()) + 2);
    }
    const CsvGrid grid = ParseCsvGrid(csv_text, file.lexically_normal().string());
    const toml::node* column = doc_.Find(fields, "column");
    const int expected_rank = column ? 1 : 2;
    if (static_cast<int>(axes.size()) != expected_rank) {
      doc_.Fail(doc_.At(axes_node),
                fmt::format("{}.axes: {} has {} axes ({}), the table gives {}", path, relative,
                            expected_rank,
                            column ? "rows, one column selected" : "rows and header columns",
                            axes.size()));
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      if (breakpoint_nodes[a]) {
        doc_.Fail(doc_.At(*breakpoint_nodes[a]),
                  fmt::format("{}.axes[{}].breakpoints: the breakpoints come from {}", path, a,
                              relative));
      }
    }
    axes[0].breakpoints = grid.rows;
    if (column) {
      values = grid.Column(doc_.String(*column, path + ".column"));
    } else {
      axes[1].breakpoints = grid.NumericColumns();
      values = grid.Flattened();
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto& b = axes[a].breakpoints;
      for (size_t i = 0; i + 1 < b.size(); ++i) {
        if (!(b[i + 1] > b[i])) {
          doc_.Fail(doc_.At(*csv),
                    fmt::format("{}.csv: breakpoints of axis {} ({}) in {} must increase "
                                "strictly: {} then {}",
                                path, a, axes[a].name, relative, b[i], b[i + 1]));
        }
      }
    }
  } else {
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string axis_path = fmt::format("{}.axes[{}]", path, a);
      if (!breakpoint_nodes[a]) {
        doc_.Fail(
            doc_.At(*axes_node.as_array()->get(a)),
            fmt::format("{}: missing required field 'breakpoints' (inline values)", axis_path));
      }
      const auto& b = axes[a].breakpoints;
      if (b.size() < 2) {
        doc_.Fail(doc_.At(*breakpoint_nodes[a]),
                  fmt::format("{}.breakpoints: at least 2 breakpoints needed", axis_path));
      }
      for (size_t i = 0; i + 1 < b.size(); ++i) {
        if (!(b[i + 1] > b[i])) {
          doc_.Fail(
              doc_.At(*breakpoint_nodes[a]->as_array()->get(i + 1)),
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
            doc_.Fail(doc_.At(v),
                      fmt::format("{}: table shape mismatch: expected an array of {} values "
                                  "along axis {} ({}, {} breakpoints), got {}",
                                  at, n, depth, axes[depth].name, n,
                                  v.is_array() ? fmt::format("{} entries", v.as_array()->size())
                                               : std::string("a ") + TypeName(v)));
          }
          size_t i = 0;
          for (const toml::node& item : *v.as_array()) {
            const std::string item_path = fmt::format("{}[{}]", at, i++);
            if (depth + 1 == axes.size()) {
              values.push_back(doc_.Number(item, item_path));
            } else {
              read(item, depth + 1, item_path);
            }
          }
        };
    read(*inline_values, 0, path + ".values");
  }
  for (const auto& [axis, odd] : mirrors) {
    if (axes[axis].breakpoints.front() != 0.0) {
      doc_.Fail(doc_.At(axes_node),
                fmt::format("{}.axes[{}].mirror: the first breakpoint must be 0 (the "
                            "data are given for {} >= 0)",
                            path, axis, axes[axis].name));
    }
    Mirror(axis, odd, &axes, &values);
  }
  const double factor = value_unit.InSystem(doc_.units());
  if (factor != 1.0) {
    for (double& v : values) v *= factor;
  }
  try {
    use.table = GriddedTable(name, value_unit.text, axes, values, interpolation);
  } catch (const InputError& e) {
    doc_.Fail(where, fmt::format("{}: {}", path, e.what()));
  }
  table_index_[name] = static_cast<int>(d->tables.size());
  table_names_.push_back(name);
  table_dimension_.push_back(value_unit.dimension);
  table_unit_text_.push_back(value_unit.text);
  d->tables.push_back(std::move(use));
}

std::vector<Term> BuildUpCompiler::LoadTerms(const toml::node& node, const std::string& path,
                                             bool tables_only, const Dimension& table_dimension) {
  if (!node.is_array()) {
    doc_.Fail(doc_.At(node),
              fmt::format("{}: expected an array of terms, e.g. [{{ table = \"...\" }}], "
                          "got a {}",
                          path, TypeName(node)));
  }
  std::vector<Term> terms;
  int k = 0;
  for (const toml::node& term_node : *node.as_array()) {
    const std::string term_path = fmt::format("{}[{}]", path, k++);
    const toml::table& table = doc_.AsTable(term_node, term_path);
    const AircraftDocument::Fields fields = doc_.Entries(
        table, term_path, {"table", "polynomial", "expression", "multiplier", "description"});
    const toml::node* table_name = doc_.Find(fields, "table");
    const toml::node* polynomial = doc_.Find(fields, "polynomial");
    const toml::node* expression = doc_.Find(fields, "expression");
    const int kinds = (table_name != nullptr) + (polynomial != nullptr) + (expression != nullptr);
    if (kinds != 1) {
      doc_.Fail(doc_.At(term_node),
                fmt::format("{}: a term is exactly one of 'table', 'polynomial', "
                            "'expression' (with an optional 'multiplier')",
                            term_path));
    }
    if (tables_only && !table_name) {
      doc_.Fail(doc_.At(term_node),
                fmt::format("{}: thrust terms must be tables (their values carry the "
                            "force unit)",
                            term_path));
    }
    Term term;
    if (table_name) {
      term.table = FindTable(*table_name, term_path + ".table", table_dimension,
                             "this build-up needs a " + table_dimension.ToString());
    } else if (polynomial) {
      const std::string poly_path = term_path + ".polynomial";
      const AircraftDocument::Fields poly_fields = doc_.Entries(
          doc_.AsTable(*polynomial, poly_path), poly_path, {"variable", "coefficients"});
      const toml::node& variable_node =
          doc_.Required(poly_fields, poly_path, "variable", doc_.At(*polynomial));
      const std::string variable = doc_.String(variable_node, poly_path + ".variable");
      if (!variables_.count(variable)) {
        UnknownVariable(variable_node, 0, poly_path + ".variable", variable);
      }
      const std::vector<double> c =
          doc_.Numbers(doc_.Required(poly_fields, poly_path, "coefficients", doc_.At(*polynomial)),
                       poly_path + ".coefficients");
      if (c.empty()) {
        doc_.Fail(doc_.At(*polynomial),
                  fmt::format("{}.coefficients: at least one coefficient", poly_path));
      }
      // Powers up to 63 are products (exact, defined for negative values).
      if (c.size() > 64) {
        doc_.Fail(doc_.At(*polynomial),
                  fmt::format("{}.coefficients: {} coefficients, at most 64 (degree 63)", poly_path,
                              c.size()));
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
      const std::string text = doc_.String(*expression, term_path + ".expression");
      term.value_result = CompileExpression(*expression, term_path + ".expression", text);
    }
    if (const toml::node* multiplier = doc_.Find(fields, "multiplier")) {
      const std::string text = doc_.String(*multiplier, term_path + ".multiplier");
      term.multiplier_result = CompileExpression(*multiplier, term_path + ".multiplier", text);
    }
    terms.push_back(term);
  }
  return terms;
}

}  // namespace bifctl
