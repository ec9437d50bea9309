// A Hopf point where beta2 (so l1) vanishes within rounding, or nearly: the
// leading-order normal form predicts nothing there, the next order does.
// Its sign is the second Lyapunov coefficient l2 of the generalised Hopf
// (Bautin) normal form (codim2.hpp, docs/two-parameter.md).
#pragma once

#include <optional>
#include <string>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct DegenerateHopfAnalysis {
  double l1 = 0.0;      // Kuznetsov's l1 from the fifth-order computation
  double l2 = 0.0;      // the second Lyapunov coefficient (l2 = 4 d, codim2.hpp)
  std::string verdict;  // in words: what l2 says about the orbits
};

// For a Hopf point whose beta2 is zero or nearly zero (h.degenerate() or
// h.nearly_degenerate()); std::nullopt for any other Hopf point, and for a
// point whose further eigenvalues make the fifth-order computation
// singular (the note then says why).
std::optional<DegenerateHopfAnalysis> AnalyseDegenerateHopf(const Model& model,
                                                            const HopfNormalForm& h,
                                                            std::string* note = nullptr);

}  // namespace bifctl
