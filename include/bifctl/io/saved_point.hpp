// A labelled point of an earlier run, read back from its JSON output to
// start a new run there (AUTO-07p's IRS): `--start FILE:LABEL`.
//
// Labels (docs/restart.md):
//   HB1, LP2, BP1, ...   the special points of the equilibrium branches, as
//                        printed and written (`label` of `normal_forms` and
//                        `hopf_points`); where one label is on several
//                        branches, K.LABEL names branch K (from 1)
//   LPC1, PD1, NS1, BPC1, UZ1
//                        the special points of the orbit branches, counted
//                        over all branches in the order of the file (BPC: a
//                        branch point of cycles); written as `label` of
//                        their `special_points`
//   E2.17, C1.40         any point by branch (from 1) and index: of an
//                        equilibrium branch (E) or an orbit branch (C)
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/cycles/cycle_events.hpp"
#include "bifctl/cycles/periodic_orbit.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

enum class SavedPointKind {
  kEquilibrium,  // a point of an equilibrium branch (a fold or branch point among them)
  kHopf,         // a Hopf point
  kOrbit,        // a periodic orbit
};

struct SavedPoint {
  std::string file, label;
  SavedPointKind kind = SavedPointKind::kEquilibrium;
  // The state (an orbit's first node), every parameter and the inputs.
  OperatingPoint at;
  std::string parameter;  // the continuation parameter of the run it came from
  int parameter_index = -1;
  std::string type;     // as written: "HB", "LP", "BP", "PD", "LPC", "" ...
  PeriodicOrbit orbit;  // kOrbit
  CyclePointType orbit_type = CyclePointType::kRegular;
  // "FILE:LABEL (the Hopf point at alpha = 0.2753014972)"
  std::string Describe() const;
};

// Reads `spec` = FILE:LABEL for `info`. InputError (exit code 2) when the
// file cannot be read or is not JSON (with line and column), was written
// for a model with other states or parameters, has no such label (the
// message lists the labels it has), or holds a malformed point.
SavedPoint ReadSavedPoint(const std::string& spec, const ModelInfo& info);
// The same for the text of such a file (`file` names it in messages).
SavedPoint ParseSavedPoint(const std::string& text, const std::string& file,
                           const std::string& label, const ModelInfo& info);

// Puts the labels LPC1, PD1, NS1, BPC1, UZ1 ... into the `special_points`
// of an array of orbit branches (cycle_json.hpp), counted over the array.
void LabelCycleSpecialPoints(nlohmann::json* cycle_branches);

// The label of a special point of an orbit branch of this type: "LPC",
// "PD", "NS", "BPC", "UZ".
std::string CycleLabelPrefix(CyclePointType type);

}  // namespace bifctl
