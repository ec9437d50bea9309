#include "bifctl/model/model_writer.hpp"

#include <fmt/format.h>

#include <sstream>

namespace bifctl {

std::string TomlString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", c);
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

namespace {

std::string Entry(const Symbol& s, const char* value_key, bool with_value) {
  std::string fields;
  auto add = [&](const std::string& f) { fields += (fields.empty() ? "" : ", ") + f; };
  if (with_value) add(fmt::format("{} = {:.17g}", value_key, s.value));
  if (!s.unit.empty()) add("unit = " + TomlString(s.unit));
  if (!s.description.empty()) add("description = " + TomlString(s.description));
  return fmt::format("{} = {{ {} }}\n", s.name, fields);
}

}  // namespace

std::string WriteModelToml(const ModelSource& source, const std::string& comment) {
  const ModelInfo& info = source.info;
  std::string out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);)
      out += line.empty() ? "#\n" : "# " + line + "\n";
    out += "\n";
  }
  out += "[model]\n";
  out += "name = " + TomlString(info.name) + "\n";
  if (!info.description.empty()) out += "description = " + TomlString(info.description) + "\n";
  out += "\n[states]\n";
  for (const auto& s : info.states) out += Entry(s, "initial", true);
  if (!info.parameters.empty()) {
    out += "\n[parameters]\n";
    for (const auto& s : info.parameters) out += Entry(s, "value", true);
  }
  if (!info.inputs.empty()) {
    out += "\n[inputs]\n";
    for (const auto& s : info.inputs) out += Entry(s, "value", true);
  }
  if (!source.definitions.empty()) {
    out += "\n[definitions]\n";
    for (const auto& d : source.definitions)
      out += d.name + " = " + TomlString(d.expression) + "\n";
  }
  out += "\n[equations]\n";
  for (size_t i = 0; i < info.states.size(); ++i)
    out += info.states[i].name + " = " + TomlString(source.equations[i]) + "\n";
  if (!source.outputs.empty()) {
    out += "\n[outputs]\n";
    for (const auto& o : source.outputs) {
      std::string fields = "expression = " + TomlString(o.expression);
      if (!o.unit.empty()) fields += ", unit = " + TomlString(o.unit);
      if (!o.description.empty()) fields += ", description = " + TomlString(o.description);
      out += fmt::format("{} = {{ {} }}\n", o.name, fields);
    }
  }
  return out;
}

}  // namespace bifctl
