#include "bifctl/model/text_model.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/gradient.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/source_text.hpp"
#include "bifctl/model/toml_guard.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

// Reads one model file; every error names file, line, column.
class Loader {
 public:
  Loader(std::string text, std::string file) : source_(std::move(text)), file_(std::move(file)) {}

  void Load(ModelSource* source, Tape* equations, Tape* outputs);

 private:
  SourceLocation At(const toml::source_position& pos) const {
    return {file_, static_cast<int>(pos.line), static_cast<int>(pos.column)};
  }
  SourceLocation At(const toml::node& node) const { return At(node.source().begin); }
  [[noreturn]] void Fail(const SourceLocation& where, const std::string& message,
                         int length = 1) const {
    throw InputError(where, message, source_.ExcerptAt(where.line, where.column, length));
  }

  // Location of byte `offset` of the string value held by `node`.
  SourceLocation InString(const toml::node& node, size_t offset) const {
    const SourceLocation where = At(node);
    const auto p = source_.InString(where.line, where.column, offset);
    return {file_, p.line, p.column};
  }
  // An error at bytes [offset, offset + length) of the string held by `node`.
  [[noreturn]] void FailInString(const toml::node& node, size_t offset, size_t length,
                                 const std::string& message) const {
    const SourceLocation begin = InString(node, offset);
    const SourceLocation end = InString(node, offset + std::max<size_t>(length, 1));
    Fail(begin, message, end.line == begin.line ? std::max(end.column - begin.column, 1) : 1);
  }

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
    if (!node->is_table()) Fail(At(*node), fmt::format("[{}] must be a table", Abbreviate(name)));
    return node->as_table();
  }

  void CheckName(const std::string& name, const toml::node& value, const char* kind) {
    const SourceLocation where = KeyOf(value);
    if (!IsIdentifier(name)) {
      Fail(where, fmt::format("{} name '{}' is not an identifier (letters, "
                              "digits, '_', starting with a letter)",
                              kind, Abbreviate(name)));
    }
    if (IsReservedName(name)) {
      Fail(where, fmt::format("{} name '{}' is reserved (a function or "
                              "constant of the expression language)",
                              kind, Abbreviate(name)));
    }
    if (auto it = kinds_.find(name); it != kinds_.end()) {
      Fail(where, fmt::format("duplicate name '{}': already a {} (line {})", Abbreviate(name),
                              it->second.first, it->second.second));
    }
    kinds_[name] = {kind, where.line};
  }

  // A symbol entry: a bare value or an inline table of known fields.
  Symbol ReadSymbol(const std::string& name, const toml::node& node, const char* kind,
                    const char* value_key, bool value_required);
  double ReadNumber(const toml::node& node, const std::string& what) const;
  std::unique_ptr<Expression> ReadExpression(const toml::node& node, const std::string& what,
                                             std::string* text);

  SourceText source_;
  std::string file_;
  std::map<std::string, std::pair<std::string, int>> kinds_;
  // Where the key of each value node is, for messages about the key.
  std::map<const toml::node*, toml::source_position> key_position_;
  SourceLocation KeyOf(const toml::node& node) const {
    auto it = key_position_.find(&node);
    return it == key_position_.end() ? At(node) : At(it->second);
  }
};

double Loader::ReadNumber(const toml::node& node, const std::string& what) const {
  if (auto v = node.value<double>()) {
    if (!std::isfinite(*v)) {
      Fail(At(node), fmt::format("{}: {} is not a finite number", what,
                                 std::isnan(*v) ? "nan" : (*v > 0 ? "inf" : "-inf")));
    }
    return *v;
  }
  if (auto s = node.value<std::string>()) {
    if (auto v = ParseValue(*s)) return *v;
    Fail(At(node), fmt::format("{}: '{}' is not a number (examples: 0.25, "
                               "-1e-3, \"15deg\")",
                               what, Abbreviate(*s)));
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
    symbol.value = ReadNumber(node, fmt::format("{} '{}'", kind, Abbreviate(name)));
    return symbol;
  }
  bool has_value = false;
  for (const auto& [key, field] : Ordered(*node.as_table())) {
    if (key == value_key) {
      symbol.value = ReadNumber(*field, fmt::format("{} '{}'", kind, Abbreviate(name)));
      has_value = true;
    } else if (key == "unit" || key == "description") {
      auto s = field->value<std::string>();
      if (!s)
        Fail(At(*field),
             fmt::format("{} '{}': {} must be a string", kind, Abbreviate(name), Abbreviate(key)));
      (key == "unit" ? symbol.unit : symbol.description) = *s;
    } else {
      Fail(KeyOf(*field),
           fmt::format("{} '{}': unknown field '{}' (known: {}, unit, "
                       "description)",
                       kind, Abbreviate(name), Abbreviate(key), value_key),
           static_cast<int>(key.size()));
    }
  }
  if (value_required && !has_value) {
    Fail(At(node), fmt::format("{} '{}' has no {}", kind, Abbreviate(name), value_key));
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
    FailInString(node, e.offset, e.length, fmt::format("{}: {}", what, e.what()));
  }
}

void Loader::Load(ModelSource* source, Tape* equation_tape, Tape* output_tape) {
  ModelInfo* info = &source->info;
  CheckTomlText(source_, file_);
  toml::table root;
  try {
    root = toml::parse(source_.text(), file_);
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
                       Abbreviate(key)),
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
                                       Abbreviate(key)));
      }
      if (!s) Fail(At(*node), fmt::format("[model] {} must be a string", Abbreviate(key)));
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
      d.expression =
          ReadExpression(*node, fmt::format("definition '{}'", Abbreviate(name)), &d.text);
      source->definitions.push_back({name, d.text, "", ""});
      definition_index[name] = definitions.size();
      definitions.push_back(std::move(d));
    }
  }

  TapeBuilder builder;
  // A definition is compiled where it is first used (so the program is as a
  // recursive compilation makes it), through SymbolRef::kExpression: chains of
  // any length without recursion.
  enum class Progress { kNew, kCompiling, kDone };
  std::vector<Progress> progress(definitions.size(), Progress::kNew);
  std::vector<int32_t> definition_slot(definitions.size(), -1);
  std::vector<size_t> chain;  // definitions being compiled, outermost first
  std::vector<SymbolResolver> definition_resolvers;

  // States, parameters and inputs by name (a model may have tens of
  // thousands, each used many times).
  std::unordered_map<std::string, std::pair<SymbolRef::Kind, int>> symbol_index;
  for (const auto& [symbols, kind] : {std::pair{&info->states, SymbolRef::Kind::kState},
                                      std::pair{&info->parameters, SymbolRef::Kind::kParameter},
                                      std::pair{&info->inputs, SymbolRef::Kind::kInput}}) {
    for (size_t i = 0; i < symbols->size(); ++i) {
      symbol_index.emplace((*symbols)[i].name, std::pair{kind, static_cast<int>(i)});
    }
  }

  // Resolves a symbol in the expression held by `node`.
  auto resolve = [&](const Expression& symbol, const toml::node& node) -> SymbolRef {
    const std::string& name = symbol.name;
    if (auto it = symbol_index.find(name); it != symbol_index.end()) {
      return {it->second.first, it->second.second};
    }
    if (auto it = definition_index.find(name); it != definition_index.end()) {
      const size_t i = it->second;
      if (progress[i] == Progress::kDone) return {SymbolRef::Kind::kSlot, definition_slot[i]};
      if (progress[i] == Progress::kCompiling) {
        const Definition& d = definitions[i];
        const auto start = std::find(chain.begin(), chain.end(), i);
        std::vector<std::string> names;
        for (auto c = start; c != chain.end(); ++c) names.push_back(definitions[*c].name);
        names.push_back(d.name);
        // A long cycle is shown by its ends.
        std::string cycle;
        for (size_t k = 0; k < names.size(); ++k) {
          if (names.size() > 12 && k == 6) {
            cycle += fmt::format("... ({} more) -> ", names.size() - 12);
            k = names.size() - 6;
          }
          cycle += names[k] + (k + 1 < names.size() ? " -> " : "");
        }
        Fail(KeyOf(*d.node), fmt::format("definitions form a cycle: {}", cycle),
             static_cast<int>(d.name.size()));
      }
      progress[i] = Progress::kCompiling;
      chain.push_back(i);
      return {SymbolRef::Kind::kExpression, 0, definitions[i].expression.get(),
              &definition_resolvers[i], [&, i](int32_t slot) {
                progress[i] = Progress::kDone;
                definition_slot[i] = slot;
                chain.pop_back();
              }};
    }
    std::string suggestion;
    int best = 3;
    for (const auto& [known, kind] : kinds_) {
      const int d = EditDistance(name, known, best);
      if (d < best) {
        best = d;
        suggestion = known;
      }
    }
    FailInString(
        node, symbol.offset, name.size(),
        fmt::format(
            "unknown symbol '{}'{}", Abbreviate(name),
            suggestion.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", suggestion)));
  };
  for (size_t i = 0; i < definitions.size(); ++i) {
    definition_resolvers.push_back(
        [&, i](const Expression& s) { return resolve(s, *definitions[i].node); });
  }
  for (size_t i = 0; i < definitions.size(); ++i) {
    if (progress[i] == Progress::kDone) continue;
    progress[i] = Progress::kCompiling;
    chain.push_back(i);
    definition_slot[i] = builder.Compile(*definitions[i].expression, definition_resolvers[i]);
    progress[i] = Progress::kDone;
    chain.pop_back();
  }

  // Equations: exactly one per state.
  const toml::table* equations = Section(root, "equations");
  std::vector<int32_t> equation_slot(info->states.size(), -1);
  source->equations.assign(info->states.size(), "");
  if (equations) {
    for (const auto& [name, node] : Ordered(*equations)) {
      const auto found = symbol_index.find(name);
      const std::optional<int> index =
          found != symbol_index.end() && found->second.first == SymbolRef::Kind::kState
              ? std::optional<int>(found->second.second)
              : std::nullopt;
      if (!index) {
        Fail(KeyOf(*node), fmt::format("equation for '{}', which is not a state", Abbreviate(name)),
             static_cast<int>(name.size()));
      }
      std::string text;
      auto e = ReadExpression(*node, fmt::format("equation for '{}'", Abbreviate(name)), &text);
      const toml::node* where = node;  // a structured binding is not captured before clang 16
      equation_slot[*index] =
          builder.Compile(*e, [&](const Expression& s) { return resolve(s, *where); });
      source->equations[*index] = text;
    }
  }
  for (size_t i = 0; i < info->states.size(); ++i) {
    if (equation_slot[i] < 0) {
      const toml::node* state = states->get(info->states[i].name);
      Fail(KeyOf(*state),
           fmt::format("state '{}' has no equation in [equations]",
                       Abbreviate(info->states[i].name)),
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
            if (!s)
              Fail(At(*field), fmt::format("output '{}': {} must be a string", Abbreviate(name),
                                           Abbreviate(key)));
            (key == "unit" ? symbol.unit : symbol.description) = *s;
          } else {
            Fail(KeyOf(*field), fmt::format("output '{}': unknown field '{}' "
                                            "(known: expression, unit, "
                                            "description)",
                                            Abbreviate(name), Abbreviate(key)));
          }
        }
        if (!expression_node)
          Fail(At(*node), fmt::format("output '{}' has no expression", Abbreviate(name)));
      }
      std::string text;
      auto e =
          ReadExpression(*expression_node, fmt::format("output '{}'", Abbreviate(name)), &text);
      // Definitions are compiled again into this program as needed (the
      // first compilation found any cycle).
      std::map<size_t, int32_t> local_definitions;
      std::vector<std::unique_ptr<SymbolResolver>> output_resolvers;
      std::function<SymbolRef(const Expression&, const toml::node&)> output_resolve =
          [&](const Expression& s, const toml::node& where) -> SymbolRef {
        if (auto it = definition_index.find(s.name); it != definition_index.end()) {
          const size_t i = it->second;
          if (auto found = local_definitions.find(i); found != local_definitions.end()) {
            return {SymbolRef::Kind::kSlot, found->second};
          }
          const Definition& d = definitions[i];
          output_resolvers.push_back(std::make_unique<SymbolResolver>(
              [&output_resolve, node = d.node](const Expression& inner) {
                return output_resolve(inner, *node);
              }));
          return {SymbolRef::Kind::kExpression, 0, d.expression.get(),
                  output_resolvers.back().get(),
                  [&, i](int32_t slot) { local_definitions[i] = slot; }};
        }
        return resolve(s, where);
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
  return LoadString(ReadInputFile(path, "model file"), path);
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
