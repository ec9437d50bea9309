#include "bifctl/simulate/events.hpp"

#include <fmt/format.h>

#include <cctype>

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

const char* kWhat = "--event";

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)); }

size_t SkipSpace(const std::string& s, size_t i, size_t end) {
  while (i < end && IsSpace(s[i])) ++i;
  return i;
}
size_t TrimEnd(const std::string& s, size_t begin, size_t end) {
  while (end > begin && IsSpace(s[end - 1])) --end;
  return end;
}

// Positions of `c` in [begin, end) outside parentheses.
std::vector<size_t> TopLevel(const std::string& s, size_t begin, size_t end,
                             const std::string& chars) {
  std::vector<size_t> found;
  int depth = 0;
  for (size_t i = begin; i < end; ++i) {
    if (s[i] == '(') ++depth;
    if (s[i] == ')') --depth;
    if (depth == 0 && chars.find(s[i]) != std::string::npos) found.push_back(i);
  }
  return found;
}

// The word `word` at top level, delimited by spaces or parentheses.
size_t FindWord(const std::string& s, size_t begin, size_t end, const std::string& word) {
  int depth = 0;
  for (size_t i = begin; i + word.size() <= end; ++i) {
    if (s[i] == '(') ++depth;
    if (s[i] == ')') --depth;
    if (depth != 0 || s.compare(i, word.size(), word) != 0) continue;
    const bool left = i == begin || IsSpace(s[i - 1]) || s[i - 1] == ')';
    const bool right =
        i + word.size() == end || IsSpace(s[i + word.size()]) || s[i + word.size()] == '(';
    if (left && right) return i;
  }
  return std::string::npos;
}

struct Comparison {
  size_t lhs_end, rhs_begin;
  std::string op;
};

// The single top-level comparison in [begin, end).
Comparison FindComparison(const std::string& s, size_t begin, size_t end, const char* role,
                          bool allow_equal_forms) {
  const auto at = TopLevel(s, begin, end, "=<>");
  if (at.empty())
    ThrowAtText(kWhat,
                fmt::format("the {} needs a comparison: '=', '>' or '<'{}", role,
                            allow_equal_forms ? ", '>=', '<='" : ""),
                s, begin, end - begin);
  Comparison c{at[0], at[0] + 1, std::string(1, s[at[0]])};
  if (at.size() >= 2 && at[1] == at[0] + 1 && s[at[1]] == '=' && s[at[0]] != '=') {
    c.op += '=';
    c.rhs_begin = at[1] + 1;
  }
  const size_t used = c.op.size();
  if (at.size() > used)
    ThrowAtText(kWhat, fmt::format("the {} has more than one comparison", role), s, at[used], 1);
  if (c.op == "=" && allow_equal_forms)
    ThrowAtText(kWhat, "a guard compares with >, <, >= or <=", s, at[0], 1);
  if (c.op.size() == 2 && !allow_equal_forms)
    ThrowAtText(kWhat,
                "an event is LHS = RHS, LHS > RHS or LHS < RHS (a crossing has no "
                "'>=' form)",
                s, at[0], 2);
  return c;
}

}  // namespace

std::string ToString(CrossingDirection d) {
  switch (d) {
    case CrossingDirection::kEither:
      return "either";
    case CrossingDirection::kRising:
      return "up";
    case CrossingDirection::kFalling:
      return "down";
  }
  return "";
}

bool EventSpec::Crosses(double before, double after) const {
  const bool rising = before < 0 && after >= 0;
  const bool falling = before > 0 && after <= 0;
  switch (direction) {
    case CrossingDirection::kEither:
      return rising || falling;
    case CrossingDirection::kRising:
      return rising;
    case CrossingDirection::kFalling:
      return falling;
  }
  return false;
}

bool EventSpec::GuardHolds(double v) const {
  if (!guard) return true;
  switch (guard_comparison) {
    case GuardComparison::kGreater:
      return v > 0;
    case GuardComparison::kGreaterEqual:
      return v >= 0;
    case GuardComparison::kLess:
      return v < 0;
    case GuardComparison::kLessEqual:
      return v <= 0;
  }
  return true;
}

bool EventSpec::HoldsAtStart(double value) const {
  if (!limit) return false;
  return direction == CrossingDirection::kRising ? value > 0 : value < 0;
}

EventSpec ParseEvent(const std::string& text, const ModelInfo& info) {
  EventSpec spec;
  spec.text = text;
  std::vector<size_t> open;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '(') open.push_back(i);
    if (text[i] == ')') {
      if (open.empty()) ThrowAtText(kWhat, "')' without a matching '('", text, i, 1);
      open.pop_back();
    }
  }
  if (!open.empty()) ThrowAtText(kWhat, "'(' is never closed", text, open.back(), 1);
  const auto commas = TopLevel(text, 0, text.size(), ",");
  const size_t main_end = commas.empty() ? text.size() : commas[0];
  bool direction_given = false;
  for (size_t k = 0; k < commas.size(); ++k) {
    const size_t begin = SkipSpace(text, commas[k] + 1, text.size());
    const size_t end = TrimEnd(text, begin, k + 1 < commas.size() ? commas[k + 1] : text.size());
    const std::string flag = text.substr(begin, end - begin);
    if (flag == "stop") {
      spec.stop = true;
    } else if (flag == "up" || flag == "down" || flag == "either") {
      spec.direction = flag == "up"     ? CrossingDirection::kRising
                       : flag == "down" ? CrossingDirection::kFalling
                                        : CrossingDirection::kEither;
      direction_given = true;
    } else if (flag.rfind("name=", 0) == 0 && flag.size() > 5) {
      spec.name = flag.substr(5);
    } else {
      ThrowAtText(kWhat,
                  fmt::format("unknown flag '{}' (known: stop, up, down, either, "
                              "name=LABEL)",
                              flag),
                  text, begin, std::max<size_t>(end - begin, 1));
    }
  }
  const size_t main_begin = SkipSpace(text, 0, main_end);
  if (main_begin == TrimEnd(text, main_begin, main_end))
    ThrowAtText(kWhat, "empty event (example: \"beta = 0, up\")", text, 0, 1);
  const size_t if_at = FindWord(text, main_begin, main_end, "if");
  const size_t crossing_end = if_at == std::string::npos ? main_end : if_at;
  const Comparison c = FindComparison(text, main_begin, crossing_end, "event", false);
  const ExpressionSymbols all{true, true, true};
  spec.function = std::make_shared<const ModelExpression>(ModelExpression::CompileDifference(
      text, main_begin, c.lhs_end, c.rhs_begin, crossing_end, info, all, kWhat));
  if (c.op != "=") {
    if (direction_given)
      ThrowAtText(kWhat, "'>' and '<' already give the direction; use '=' with up/down", text,
                  c.lhs_end, 1);
    spec.limit = true;
    spec.direction = c.op == ">" ? CrossingDirection::kRising : CrossingDirection::kFalling;
  }
  if (if_at != std::string::npos) {
    const size_t guard_begin = SkipSpace(text, if_at + 2, main_end);
    if (guard_begin >= TrimEnd(text, guard_begin, main_end))
      ThrowAtText(kWhat, "'if' needs a condition (example: \"beta = 0 if p > 0\")", text, if_at, 2);
    const Comparison g = FindComparison(text, guard_begin, main_end, "guard", true);
    spec.guard = std::make_shared<const ModelExpression>(ModelExpression::CompileDifference(
        text, guard_begin, g.lhs_end, g.rhs_begin, main_end, info, all, kWhat));
    spec.guard_comparison = g.op == ">"    ? GuardComparison::kGreater
                            : g.op == ">=" ? GuardComparison::kGreaterEqual
                            : g.op == "<"  ? GuardComparison::kLess
                                           : GuardComparison::kLessEqual;
  }
  if (spec.name.empty()) {
    spec.name = text.substr(main_begin, TrimEnd(text, main_begin, main_end) - main_begin);
  }
  return spec;
}

}  // namespace bifctl
