#include "bifctl/cycles/cycle_events.hpp"

#include <cmath>
#include <complex>

namespace bifctl {

std::string ToString(CyclePointType t) {
  switch (t) {
    case CyclePointType::kRegular:
      return "";
    case CyclePointType::kStart:
      return "start";
    case CyclePointType::kEnd:
      return "end";
    case CyclePointType::kFold:
      return "LPC";
    case CyclePointType::kPeriodDoubling:
      return "PD";
    case CyclePointType::kNeimarkSacker:
      return "NS";
    case CyclePointType::kBranchPoint:
      return "BP";
    case CyclePointType::kUserValue:
      return "UZ";
  }
  return "";
}

std::optional<CyclePointType> CyclePointTypeFromString(const std::string& s) {
  for (CyclePointType t :
       {CyclePointType::kRegular, CyclePointType::kStart, CyclePointType::kEnd,
        CyclePointType::kFold, CyclePointType::kPeriodDoubling, CyclePointType::kNeimarkSacker,
        CyclePointType::kBranchPoint, CyclePointType::kUserValue}) {
    if (ToString(t) == s) return t;
  }
  return std::nullopt;
}

namespace {

double ShiftedProduct(const Eigen::VectorXcd& mu, double shift) {
  std::complex<double> product = 1.0;
  for (int i = 0; i < mu.size(); ++i) product *= (mu[i] + shift) / (1.0 + std::abs(mu[i]));
  return product.real();
}

}  // namespace

double BranchPointTest(const Eigen::VectorXcd& mu) { return ShiftedProduct(mu, -1.0); }
double PeriodDoublingTest(const Eigen::VectorXcd& mu) { return ShiftedProduct(mu, 1.0); }

double NeimarkSackerTest(const Eigen::VectorXcd& mu) {
  std::complex<double> product = 1.0;
  for (int i = 0; i < mu.size(); ++i) {
    for (int j = i + 1; j < mu.size(); ++j) {
      const std::complex<double> p = mu[i] * mu[j];
      product *= (p - 1.0) / (1.0 + std::abs(p));
    }
  }
  return product.real();
}

double BranchPointTest(const FloquetMultipliers& m) { return BranchPointTest(m.Nontrivial()); }
double PeriodDoublingTest(const FloquetMultipliers& m) {
  return PeriodDoublingTest(m.Nontrivial());
}
double NeimarkSackerTest(const FloquetMultipliers& m) { return NeimarkSackerTest(m.Nontrivial()); }

bool HasUnitCirclePair(const FloquetMultipliers& m, double tolerance) {
  const Eigen::VectorXcd mu = m.Nontrivial();
  for (int i = 0; i < mu.size(); ++i) {
    if (mu[i].imag() > tolerance && std::abs(std::abs(mu[i]) - 1.0) < tolerance) return true;
  }
  return false;
}

}  // namespace bifctl
