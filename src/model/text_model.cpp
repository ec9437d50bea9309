#include "bifctl/model/text_model.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/gradient.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

// Reads one model file; every error names file, line, column.
class Loader {
 public:
  Loader(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {
    std::istringstream in(text_);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }

  void Load(ModelSource* source, Tape* equations, Tape* outputs);

 private:
  SourceLocation At(const toml::source_position& pos) const {
    return {file_, static_cast<int>(pos.line), static_cast<int>(pos.column)};
  }
  SourceLocation At(const toml::node& node) const { return At(node.source().begin); }
  // The source line with a caret under the column.
  std::string Excerpt(const SourceLocation& where, int length = 1) const {
    if (where.line <= 0 || where.line > static_cast<int>(lines_.size())) return "";
    const std::string& line = lines_[where.line - 1];
    std::string caret(std::max(where.column - 1, 0), ' ');
    caret += '^';
    if (length > 1) caret += std::string(length - 1, '~');
    return line + "\n    " + caret;
  }
  [[noreturn]] void Fail(const SourceLocation& where, const std::string& message,
                         int length = 1) const {
    throw InputError(where, message, Excerpt(where, length));
  }

  // Location of character `offset` of the string value held by `node`.
  SourceLocation InString(const toml::node& node, int offset) const;

  // Entries of a table in file order (toml++ tables are sorted by key).
  std::vector<std::pair<std::string, const toml::node*>> Ordered(const toml::table& table) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [key, node] : table) {
      entries.emplace_back(std::string(key.str()), &node);
      key_position_[&node] = key.source().begin;
    }
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      const auto pa = a.second->source().begin, pb = b.second->source().begin;
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    return entries;
  }

  const toml::table* Section(const toml::table& root, const char* name) const {
    const toml::node* node = root.get(name);
    if (!node) return nullptr;
    if (!node->is_table()) Fail(At(*node), fmt::format("[{}] must be a table", name));
    return node->as_table();
  }

  void CheckName(const std::string& name, const toml::node& value, const char* kind) {
    const SourceLocation where = KeyOf(value);
    if (!IsIdentifier(name)) {
      Fail(where, fmt::format("{} name '{}' is not an identifier (letters, "
                              "digits, '_', starting with a letter)",
                              kind, name));
    }
    if (IsReservedName(name)) {
      Fail(where, fmt::format("{} name '{}' is reserved (a function or "
                              "constant of the expression language)",
                              kind, name));
    }
    if (auto it = kinds_.find(name); it != kinds_.end()) {
      Fail(where, fmt::format("duplicate name '{}': already a {} (line {})", name, it->second.first,
                              it->second.second));
    }
    kinds_[name] = {kind, where.line};
  }

  // A symbol entry: a bare value or an inline table of known fields.
  Symbol ReadSymbol(const std::string& name, const toml::node& node, const char* kind,
                    const char* value_key, bool value_required);
  double ReadNumber(const toml::node& node, const std::string& what) const;
  std::unique_ptr<Expression> ReadExpression(const toml::node& node, const std::string& what,
                                             std::string* text);

  std::string text_;
  std::string file_;
  std::vector<std::string> lines_;
  std::map<std::string, std::pair<std::string, int>> kinds_;
  // Where the key of each value node is, for messages about the key.
  std::map<const toml::node*, toml::source_position> key_position_;
  SourceLocation KeyOf(const toml::node& node) const {
    auto it = key_position_.find(&node);
    return it == key_position_.end() ? At(node) : At(it->second);
  }
};

SourceLocation Loader::InString(const toml::node& node, int offset) const {
  SourceLocation where = At(node);
  if (where.line <= 0 || where.line > static_cast<int>(lines_.size())) return where;
  // Skip the opening quotes (and the newline right after a """ opener).
  int line = where.line - 1;
  size_t col = static_cast<size_t>(where.column - 1);
  const std::string& first = lines_[line];
  size_t quotes = 1;
  if (first.compare(col, 3, "\"\"\"") == 0 || first.compare(col, 3, "'''") == 0) quotes = 3;
  col += quotes;
  if (quotes == 3 && col >= first.size()) {
    ++line;
    col = 0;
  }
  for (int i = 0; i < offset && line < static_cast<int>(lines_.size()); ++i) {
    if (col >= lines_[line].size()) {
      ++line;
      col = 0;
    } else {
      ++col;
    }
  }
  return {file_, line + 1, static_cast<int>(col) + 1};
}

double Loader::ReadNumber(const toml::node& node, const std::string& what) const {
  if (auto v = node.value<double>()) return *v;
  if (auto s = node.value<std::string>()) {
    if (auto v = ParseValue(*s)) return *v;
    Fail(At(node), fmt::format("{}: '{}' is not a number (examples: 0.25, "
                               "-1e-3, \"15deg\")",
                               what, *s));
  }
  Fail(At(node), fmt::format("{}: expected a number, got a {}", what,
                             toml::impl::node_type_friendly_names[static_cast<int>(node.type())]));
}

Symbol Loader::ReadSymbol(const std::string& name, const toml::node& node, const char* kind,
                          const char* value_key, bool value_required) {
  CheckName(name, node, kind);
  Symbol symbol;
  symbol.name = name;
  if (!node.is_table()) {
    symbol.value = ReadNumber(node, fmt::format("{} '{}'", kind, name));
    return symbol;
  }
  bool has_value = false;
  for (const auto& [key, field] : Ordered(*node.as_table())) {
    if (key == value_key) {
      symbol.value = ReadNumber(*field, fmt::format("{} '{}'", kind, name));
      has_value = true;
    } else if (key == "unit" || key == "description") {
      auto s = field->value<std::string>();
      if (!s) Fail(At(*field), fmt::format("{} '{}': {} must be a string", kind, name, key));
      (key == "unit" ? symbol.unit : symbol.description) = *s;
    } else {
      Fail(KeyOf(*field),
           fmt::format("{} '{}': unknown field '{}' (known: {}, unit, "
                       "description)",
                       kind, name, key, value_key),
           static_cast<int>(key.size()));
    }
  }
  if (value_required && !has_value) {
    Fail(At(node), fmt::format("{} '{}' has no {}", kind, name, value_key));
  }
  return symbol;
}

std::unique_ptr<Expression> Loader::ReadExpression(const toml::node& node, const std::string& what,
                                                   std::string* text) {
  if (auto v = node.value<double>()) {
    *text = fmt::format("{}", *v);
  } else if (auto s = node.value<std::string>()) {
    *text = *s;
  } else {
    Fail(At(node), fmt::format("{} must be an expression in a string", what));
  }
  try {
    return ParseExpression(*text);
  } catch (const ExpressionError& e) {
    Fail(InString(node, e.offset), fmt::format("{}: {}", what, e.what()), std::max(e.length, 1));
  }
}

void Loader::Load(ModelSource* source, Tape* equation_tape, Tape* output_tape) {
  ModelInfo* info = &source->info;
  toml::table root;
  try {
    root = toml::parse(text_, file_);
  } catch (const toml::parse_error& e) {
    Fail(At(e.source().begin), std::string(e.description()));
  }
  static const std::set<std::string> kSections = {
      "model", "states", "parameters", "inputs", "definitions", "equations", "outputs"};
  for (const auto& [key, node] : Ordered(root)) {
    if (!kSections.count(key)) {
      Fail(KeyOf(*node),
           fmt::format("unknown section '{}' (known: model, states, "
                       "parameters, inputs, definitions, equations, outputs)",
                       key),
           static_cast<int>(key.size()));
    }
  }

  info->source = file_;
  if (const toml::table* model = Section(root, "model")) {
    for (const auto& [key, node] : Ordered(*model)) {
      auto s = node->value<std::string>();
      if ((key != "name" && key != "description")) {
        Fail(KeyOf(*node), fmt::format("[model]: unknown field '{}' (known: name, "
                                       "description)",
                                       key));
      }
      if (!s) Fail(At(*node), fmt::format("[model] {} must be a string", key));
      (key == "name" ? info->name : info->description) = *s;
    }
  }
  if (info->name.empty()) {
    const size_t slash = file_.find_last_of('/');
    info->name = file_.substr(slash == std::string::npos ? 0 : slash + 1);
  }

  const toml::table* states = Section(root, "states");
  if (!states || states->empty()) {
    Fail({file_, 1, 1},
         "the model has no [states] section (at least one "
         "state is required)");
  }
  for (const auto& [name, node] : Ordered(*states))
    info->states.push_back(ReadSymbol(name, *node, "state", "initial", false));
  if (const toml::table* t = Section(root, "parameters")) {
    for (const auto& [name, node] : Ordered(*t))
      info->parameters.push_back(ReadSymbol(name, *node, "parameter", "value", true));
  }
  if (const toml::table* t = Section(root, "inputs")) {
    for (const auto& [name, node] : Ordered(*t))
      info->inputs.push_back(ReadSymbol(name, *node, "input", "value", false));
  }

  // Definitions: parse all, then compile in dependency order.
  struct Definition {
    std::string name;
    const toml::node* node;
    std::unique_ptr<Expression> expression;
    std::string text;
  };
  std::vector<Definition> definitions;
  std::map<std::string, size_t> definition_index;
  if (const toml::table* t = Section(root, "definitions")) {
    for (const auto& [name, node] : Ordered(*t)) {
      CheckName(name, *node, "definition");
      Definition d{name, node, nullptr, ""};
      d.expression = ReadExpression(*node, fmt::format("definition '{}'", name), &d.text);
      source->definitions.push_back({name, d.text, "", ""});
      definition_index[name] = definitions.size();
      definitions.push_back(std::move(d));
    }
  }

  TapeBuilder builder;
  std::map<std::string, int32_t> definition_slot;
  std::vector<int> state_of_definition;  // 0 new, 1 in progress, 2 done
  state_of_definition.assign(definitions.size(), 0);
  std::vector<std::string> chain;

  // Resolves a symbol in the expression held by `node`; compiles
  // definitions on first use (depth first, so cycles are found).
  std::function<SymbolRef(const Expression&, const toml::node&, const std::string&)> resolve;
  std::function<int32_t(size_t)> compile_definition = [&](size_t i) {
    Definition& d = definitions[i];
    if (state_of_definition[i] == 2) return definition_slot[d.name];
    if (state_of_definition[i] == 1) {
      std::string cycle;
      auto start = std::find(chain.begin(), chain.end(), d.name);
      for (auto it = start; it != chain.end(); ++it) cycle += *it + " -> ";
      cycle += d.name;
      Fail(At(*d.node), fmt::format("definitions form a cycle: {}", cycle),
           static_cast<int>(d.name.size()));
    }
    state_of_definition[i] = 1;
    chain.push_back(d.name);
    const int32_t slot = builder.Compile(
        *d.expression, [&](const Expression& s) { return resolve(s, *d.node, d.text); });
    chain.pop_back();
    state_of_definition[i] = 2;
    definition_slot[d.name] = slot;
    return slot;
  };
  resolve = [&](const Expression& symbol, const toml::node& node,
                const std::string& text) -> SymbolRef {
    const std::string& name = symbol.name;
    if (auto i = info->FindState(name)) return {SymbolRef::Kind::kState, *i};
    if (auto i = info->FindParameter(name)) return {SymbolRef::Kind::kParameter, *i};
    if (auto i = info->FindInput(name)) return {SymbolRef::Kind::kInput, *i};
    if (auto it = definition_index.find(name); it != definition_index.end())
      return {SymbolRef::Kind::kSlot, compile_definition(it->second)};
    std::string suggestion;
    int best = 3;
    for (const auto& [known, kind] : kinds_) {
      const int d = EditDistance(name, known);
      if (d < best) {
        best = d;
        suggestion = known;
      }
    }
    (void)text;
    Fail(InString(node, symbol.offset),
         fmt::format(
             "unknown symbol '{}'{}", name,
             suggestion.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", suggestion)),
         static_cast<int>(name.size()));
  };
  for (size_t i = 0; i < definitions.size(); ++i) compile_definition(i);

  // Equations: exactly one per state.
  const toml::table* equations = Section(root, "equations");
  std::vector<int32_t> equation_slot(info->states.size(), -1);
  source->equations.assign(info->states.size(), "");
  if (equations) {
    for (const auto& [name, node] : Ordered(*equations)) {
      auto index = info->FindState(name);
      if (!index) {
        Fail(KeyOf(*node), fmt::format("equation for '{}', which is not a state", name),
             static_cast<int>(name.size()));
      }
      std::string text;
      auto e = ReadExpression(*node, fmt::format("equation for '{}'", name), &text);
      equation_slot[*index] =
          builder.Compile(*e, [&](const Expression& s) { return resolve(s, *node, text); });
      source->equations[*index] = text;
    }
  }
  for (size_t i = 0; i < info->states.size(); ++i) {
    if (equation_slot[i] < 0) {
      const toml::node* state = states->get(info->states[i].name);
      Fail(KeyOf(*state),
           fmt::format("state '{}' has no equation in [equations]", info->states[i].name),
           static_cast<int>(info->states[i].name.size()));
    }
    builder.AddResult(equation_slot[i]);
  }
  *equation_tape = builder.Finish();

  if (const toml::table* t = Section(root, "outputs")) {
    TapeBuilder output_builder;
    for (const auto& [name, node] : Ordered(*t)) {
      CheckName(name, *node, "output");
      Symbol symbol;
      symbol.name = name;
      const toml::node* expression_node = node;
      if (node->is_table()) {
        expression_node = nullptr;
        for (const auto& [key, field] : Ordered(*node->as_table())) {
          if (key == "expression") {
            expression_node = field;
          } else if (key == "unit" || key == "description") {
            auto s = field->value<std::string>();
            if (!s) Fail(At(*field), fmt::format("output '{}': {} must be a string", name, key));
            (key == "unit" ? symbol.unit : symbol.description) = *s;
          } else {
            Fail(KeyOf(*field), fmt::format("output '{}': unknown field '{}' "
                                            "(known: expression, unit, "
                                            "description)",
                                            name, key));
          }
        }
        if (!expression_node) Fail(At(*node), fmt::format("output '{}' has no expression", name));
      }
      std::string text;
      auto e = ReadExpression(*expression_node, fmt::format("output '{}'", name), &text);
      // Definitions are compiled again into this program as needed.
      std::map<std::string, int32_t> local_definitions;
      std::function<SymbolRef(const Expression&, const toml::node&)> output_resolve;
      output_resolve = [&](const Expression& s, const toml::node& where) -> SymbolRef {
        if (auto it = definition_index.find(s.name); it != definition_index.end()) {
          auto found = local_definitions.find(s.name);
          if (found != local_definitions.end()) return {SymbolRef::Kind::kSlot, found->second};
          const Definition& d = definitions[it->second];
          const int32_t slot = output_builder.Compile(*d.expression, [&](const Expression& inner) {
            return output_resolve(inner, *d.node);
          });
          local_definitions[s.name] = slot;
          return {SymbolRef::Kind::kSlot, slot};
        }
        return resolve(s, where, "");
      };
      output_builder.AddResult(output_builder.Compile(
          *e, [&](const Expression& s) { return output_resolve(s, *expression_node); }));
      info->outputs.push_back(symbol);
      source->outputs.push_back({name, text, symbol.unit, symbol.description});
    }
    *output_tape = output_builder.Finish();
  }
}

// Per-thread scratch so that evaluation allocates only once per type.
}  // namespace

std::shared_ptr<TextModel> TextModel::LoadString(const std::string& text,
                                                 const std::string& source_name) {
  auto model = std::shared_ptr<TextModel>(new TextModel());
  Loader loader(text, source_name);
  loader.Load(&model->source_, &model->equation_tape_, &model->output_tape_);
  model->text_ = text;
  return model;
}

std::shared_ptr<TextModel> TextModel::LoadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the model file");
  RecordInputFile(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadString(buffer.str(), path);
}

template <class T>
void TextModel::EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const {
  T* s = TapeScratch<T, TextModel>(equation_tape_.code().size());
  equation_tape_.Run(x, p, u, s);
  const auto& results = equation_tape_.results();
  for (size_t i = 0; i < results.size(); ++i) f[i] = s[results[i]];
}

void TextModel::Evaluate(const double* x, const double* p, const double* u, double* f) const {
  equation_tape_.RunCached(x, p, u, source_.info.parameter_count(), f);
}
void TextModel::Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const {
  EvaluateGeneric(x, p, u, f);
}
void TextModel::Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const {
  EvaluateGeneric(x, p, u, f);
}
void TextModel::Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                         ComplexJet3* f) const {
  EvaluateGeneric(x, p, u, f);
}
void TextModel::Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                         ComplexJet5* f) const {
  EvaluateGeneric(x, p, u, f);
}

bool TextModel::EvaluateJacobian(const double* x, const double* p, const double* u, int parameter,
                                 double* f, double* jacobian) const {
  const ModelInfo& info = source_.info;
  return VectorModeJacobian(info.state_count(), info.parameter_count(), info.input_count(), x, p, u,
                            parameter, f, jacobian,
                            [this](const auto* xs, const auto* ps, const auto* us, auto* fs) {
                              EvaluateGeneric(xs, ps, us, fs);
                            });
}

std::vector<std::string> TextModel::EquationText() const {
  std::vector<std::string> lines;
  for (size_t i = 0; i < source_.equations.size(); ++i)
    lines.push_back(fmt::format("{}' = {}", source_.info.states[i].name, source_.equations[i]));
  return lines;
}

void TextModel::EvaluateOutputs(const double* x, const double* p, const double* u,
                                double* y) const {
  double* s = TapeScratch<double, TextModel>(output_tape_.code().size());
  output_tape_.Run(x, p, u, s);
  const auto& results = output_tape_.results();
  for (size_t i = 0; i < results.size(); ++i) y[i] = s[results[i]];
}

}  // namespace bifctl
