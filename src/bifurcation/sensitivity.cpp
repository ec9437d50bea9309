#include "bifctl/bifurcation/sensitivity.hpp"

#include <cmath>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::vector<HopfSensitivity> ComputeHopfSensitivities(const Model& model,
                                                      const HopfNormalForm& hopf,
                                                      const HopfOptions& options) {
  const ModelInfo& info = model.info();
  std::vector<HopfSensitivity> rows;
  for (int j = 0; j < info.parameter_count(); ++j) {
    if (j == hopf.parameter) continue;
    HopfSensitivity row;
    row.parameter = info.parameters[j].name;
    row.value = hopf.point.p[j];
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(hopf.point.p.size());
    dp[j] = 1.0;
    const auto rate = EigenvalueRate(model, hopf.point, dp, hopf.r, hopf.l);
    // Without a transversal crossing mu_c does not move smoothly.
    row.dmu_c = hopf.transversal() ? -rate.real() / hopf.transversality : std::nan("");
    auto beta2_at = [&](double delta) {
      OperatingPoint at = hopf.point;
      at.p[j] += delta;
      if (std::isfinite(row.dmu_c)) at.p[hopf.parameter] += row.dmu_c * delta;  // first order
      return ComputeHopfNormalForm(model, at, hopf.parameter, options).beta2;
    };
    const double h = 1e-3 * (row.value != 0.0 ? std::abs(row.value) : 1.0);
    try {
      const double p1 = beta2_at(h), m1 = beta2_at(-h);
      const double p2 = beta2_at(0.5 * h), m2 = beta2_at(-0.5 * h);
      const double coarse = (p1 - m1) / (2 * h), fine = (p2 - m2) / h;
      row.dbeta2 = (4 * fine - coarse) / 3;
      row.d2beta2 = (p1 - 2 * hopf.beta2 + m1) / (h * h);
    } catch (const NumericalError&) {
      row.dbeta2 = std::nan("");
      row.d2beta2 = std::nan("");
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace bifctl
