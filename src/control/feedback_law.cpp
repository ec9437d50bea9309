#include "bifctl/control/feedback_law.hpp"

#include <fmt/format.h>

#include <map>

namespace bifctl {

namespace {

// Factor multiplicities: {beta: 2, p: 1}.
std::vector<std::pair<int, int>> Powers(const Monomial& m) {
  std::vector<std::pair<int, int>> powers;
  for (int f : m.factors) {
    if (!powers.empty() && powers.back().first == f) {
      ++powers.back().second;
    } else {
      powers.emplace_back(f, 1);
    }
  }
  return powers;
}

std::string Variable(const FeedbackLaw& law, int f, bool latex) {
  const Measurement& m = law.measurements[f];
  // A deviation from a nonzero reference is written out in parentheses.
  std::string v = m.expression.empty() ? m.name : m.expression;
  if (latex) {
    std::string name = m.name;
    const size_t underscore = name.find('_');
    if (underscore != std::string::npos)
      name = name.substr(0, underscore) + "_{" + name.substr(underscore + 1) + "}";
    static const std::map<std::string, std::string> greek = {
        {"alpha", "\\alpha"}, {"beta", "\\beta"},   {"phi", "\\phi"},     {"theta", "\\theta"},
        {"psi", "\\psi"},     {"gamma", "\\gamma"}, {"omega", "\\omega"}, {"mu", "\\mu"}};
    if (auto it = greek.find(name); it != greek.end()) name = it->second;
    return name;
  }
  const bool compound = v.find_first_of("+- ") != std::string::npos;
  return compound ? "(" + v + ")" : v;
}

}  // namespace

std::string FeedbackLaw::MonomialText(int k) const {
  std::string out;
  for (const auto& [f, power] : Powers(monomials[k])) {
    if (!out.empty()) out += "*";
    out += Variable(*this, f, false);
    if (power > 1) out += fmt::format("^{}", power);
  }
  return out;
}

std::string FeedbackLaw::GainName(int k) const {
  std::string name = "K_" + input_names[monomials[k].input];
  for (const auto& [f, power] : Powers(monomials[k])) {
    name += "_" + measurements[f].name;
    if (power > 1) name += std::to_string(power);
  }
  return name;
}

std::string FeedbackLaw::Formula(int input, int digits) const {
  std::string out;
  for (size_t k = 0; k < monomials.size(); ++k) {
    if (monomials[k].input != input || gains[k] == 0.0) continue;
    const double g = gains[k];
    const std::string magnitude = fmt::format("{:.{}g}", std::abs(g), digits);
    if (out.empty()) {
      out += (g < 0 ? "-" : "") + magnitude;
    } else {
      out += (g < 0 ? " - " : " + ") + magnitude;
    }
    out += "*" + MonomialText(static_cast<int>(k));
  }
  return out.empty() ? "0" : out;
}

std::string FeedbackLaw::LatexFormula(int input, int digits) const {
  std::string out;
  for (size_t k = 0; k < monomials.size(); ++k) {
    if (monomials[k].input != input || gains[k] == 0.0) continue;
    const double g = gains[k];
    std::string term = fmt::format("{:.{}g}", std::abs(g), digits);
    // 1.5e-05 -> 1.5 \times 10^{-5}
    if (const size_t e = term.find('e'); e != std::string::npos)
      term =
          term.substr(0, e) + " \\times 10^{" + std::to_string(std::stoi(term.substr(e + 1))) + "}";
    term += "\\,";
    for (const auto& [f, power] : Powers(monomials[k])) {
      term += Variable(*this, f, true);
      if (power > 1) term += fmt::format("^{{{}}}", power);
    }
    out += out.empty() ? (g < 0 ? "-" : "") : (g < 0 ? " - " : " + ");
    out += term;
  }
  std::string name = input_names[input];
  if (const size_t u = name.find('_'); u != std::string::npos)
    name = name.substr(0, u) + "_{" + name.substr(u + 1) + "}";
  return name + " = " + (out.empty() ? "0" : out);
}

std::vector<Monomial> AllMonomials(int input_count, int measurement_count,
                                   const std::vector<int>& degrees) {
  std::vector<Monomial> out;
  for (int input = 0; input < input_count; ++input) {
    for (int degree : degrees) {
      std::vector<int> f(degree, 0);
      // Non-decreasing index tuples of length `degree`.
      for (;;) {
        out.push_back({input, f});
        int i = degree - 1;
        while (i >= 0 && f[i] == measurement_count - 1) --i;
        if (i < 0) break;
        ++f[i];
        for (int j = i + 1; j < degree; ++j) f[j] = f[i];
      }
    }
  }
  return out;
}

}  // namespace bifctl
