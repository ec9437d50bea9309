#include "bifctl/twoparam/degenerate_hopf.hpp"

#include <fmt/format.h>

#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/codim2.hpp"

namespace bifctl {

std::optional<DegenerateHopfAnalysis> AnalyseDegenerateHopf(const Model& model,
                                                            const HopfNormalForm& h,
                                                            std::string* note) {
  if (!h.degenerate() && !h.nearly_degenerate()) return std::nullopt;
  GeneralisedHopfNormalForm g;
  try {
    g = ComputeGeneralisedHopfNormalForm(model, h.point);
  } catch (const NumericalError& e) {
    if (note) *note = fmt::format("l2 not computed: {}", e.what());
    return std::nullopt;
  }
  DegenerateHopfAnalysis a;
  a.l1 = g.l1;
  a.l2 = g.l2;
  // The Bautin normal form rho' = rho (beta1 + l1 rho^2 + l2 rho^4): at
  // l1 = 0 the orbits' amplitude grows as the fourth root of beta1, stable
  // for l2 < 0; where l1 has the other sign (in a second parameter) a fold
  // of cycles joins a small and a large orbit.
  const std::string others =
      h.other_unstable_count > 0
          ? fmt::format(
                " (but the equilibrium has {} other unstable eigenvalue{}: orbits unstable)",
                h.other_unstable_count, h.other_unstable_count == 1 ? "" : "s")
          : "";
  if (g.l2 < 0) {
    a.verdict = fmt::format(
        "l2 < 0: at this point the onset is soft, stable orbits whose amplitude grows as the "
        "fourth root of the distance{}; where l1 > 0 nearby in another parameter it is hard, "
        "with a fold of cycles bounding a region of two attractors",
        others);
  } else if (g.l2 > 0) {
    a.verdict = fmt::format(
        "l2 > 0: at this point the onset is hard, unstable orbits whose amplitude grows as the "
        "fourth root of the distance{}; where l1 < 0 nearby in another parameter the small "
        "stable orbits end at a fold of cycles, with a jump",
        others);
  } else {
    a.verdict = "l2 = 0: degenerate at fifth order too; no prediction";
  }
  return a;
}

}  // namespace bifctl
