// The F-16 subsonic model of NASA TP-1538 as printed by Stevens & Lewis
// (data: shared/data/f16, see its README): table aerodynamics, the book's
// atmosphere and engine, on the rigid-body equations of rigid_body.hpp.
//
// Forms (built-in names; append _linear or _cubic to choose the table
// interpolant, defaults in brackets):
//   f16        [linear]  the book's 13 states V alpha beta phi theta psi p q
//                        r north east altitude power (reproduces the check
//                        case of Table 3.5-2)
//   f16_flight [cubic]   8 states V alpha beta phi theta p q r: heading and
//                        position dropped, altitude a parameter (frozen),
//                        engine power at its commanded value; its equilibria
//                        are steady climbs, turns and spins
//   f16_long   [cubic]   4 states V alpha theta q (longitudinal only)
//   f16_roll   [cubic]   5 states alpha beta p q r at fixed V, gravity
//                        neglected (roll coupling; steady rolls are its
//                        equilibria)
//   f16_roll7  [cubic]   7 states alpha beta p q r phi theta at fixed V with
//                        gravity
// Controls are parameters (so they can be continued): throttle (0..1),
// elevator, aileron, rudder in rad (tables take deg); inputs d_throttle,
// d_elevator, d_aileron, d_rudder are increments added to them (feedback).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/table.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/generic_model.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Geometry of the data (ft, ft^2), constants.csv.
struct F16Geometry {
  static constexpr double kWingArea = 300.0;          // S, ft^2
  static constexpr double kSpan = 30.0;               // b, ft
  static constexpr double kChord = 11.32;             // cbar, ft
  static constexpr double kReferenceCg = 0.35;        // xcg_ref, fraction of cbar
  static constexpr double kBookDegPerRad = 57.29578;  // the book's conversion
};

struct F16Tables {
  Interpolation interpolation = Interpolation::kLinear;
  GriddedTable cx, cm;                  // (alpha_deg, elevator_deg)
  GriddedTable cz0;                     // (alpha_deg)
  GriddedTable cl, cn;                  // (alpha_deg, beta_deg), odd in beta (stored for |beta|)
  GriddedTable dlda, dldr, dnda, dndr;  // (alpha_deg, beta_deg)
  // Damping derivatives (alpha_deg): CXq CYr CYp CZq Clr Clp Cmq Cnr Cnp.
  std::array<GriddedTable, 9> damp;
  GriddedTable thrust_idle, thrust_mil, thrust_max;  // (mach, altitude_ft), lbf
  // All tables, for diagnostics.
  std::vector<const GriddedTable*> All() const;
};

// Reads cx.csv ... thrust_max.csv from a directory. InputError naming the
// file (and line and column) when a file is missing or malformed.
std::shared_ptr<const F16Tables> LoadF16Tables(const std::string& directory,
                                               Interpolation interpolation);
// The tables compiled in from shared/data/f16 at configure time; InputError
// when the build did not find them.
std::shared_ptr<const F16Tables> BuiltinF16Tables(Interpolation interpolation);

template <class T>
struct F16Coefficients {
  T cx, cy, cz, cl, cm, cn;  // body axes, totals incl. damping and c.g. shift
};

// The book's build-up (subroutine F): angles in deg, rates in rad/s, speed
// ft/s, xcg fraction of cbar.
template <class T>
F16Coefficients<T> F16Aerodynamics(const F16Tables& tables, const T& speed, const T& alpha_deg,
                                   const T& beta_deg, const T& elevator_deg, const T& aileron_deg,
                                   const T& rudder_deg, const T& p, const T& q, const T& r,
                                   const T& xcg);

// Engine (book's TGEAR, THRUST, PDOT): commanded power (percent) of a
// throttle setting, thrust (lbf) at power (percent), altitude (ft) and Mach,
// power rate (percent/s).
template <class T>
T F16CommandedPower(const T& throttle);
template <class T>
T F16Thrust(const F16Tables& tables, const T& power, const T& altitude, const T& mach);
template <class T>
T F16PowerRate(const T& power, const T& commanded_power);

// The forms are those of every aircraft model (reduced_forms.hpp).
using F16Form = AircraftForm;

class F16Model final : public GenericModel<F16Model> {
 public:
  F16Model(F16Form form, std::shared_ptr<const F16Tables> tables);
  const ModelInfo& info() const override { return info_; }
  std::vector<std::string> EquationText() const override;

  F16Form form() const { return form_; }
  const F16Tables& tables() const { return *tables_; }
  // With linear tables: the first table breakpoint where the derivative of f
  // is undefined at this point, in words; nullopt when f is smooth there.
  std::optional<std::string> NonSmoothAt(const OperatingPoint& at) const;

 private:
  friend class GenericModel<F16Model>;
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const;
  F16Form form_;
  std::shared_ptr<const F16Tables> tables_;
  ModelInfo info_;
};

// Rhs is defined in f16.cpp, which instantiates the evaluations.
extern template class GenericModel<F16Model>;

// The F-16 built-in of a name (see above), or nullptr if the name is not one.
ModelPtr MakeF16Model(const std::string& name);
std::vector<std::string> F16ModelNames();

}  // namespace bifctl
