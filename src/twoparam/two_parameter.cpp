#include "bifctl/twoparam/two_parameter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/hopf_curve.hpp"
#include "bifctl/twoparam/hopf_interactions.hpp"

namespace bifctl {

std::string ToString(CodimOneKind k) { return k == CodimOneKind::kFold ? "LP" : "HB"; }

bool TwoParameterOptions::IsValid(std::string* why) const {
  if (!(first_min < first_max) || !(second_min < second_max)) {
    *why = "the ranges of the two parameters must not be empty";
    return false;
  }
  return curve.IsValid(why);
}

bool TwoParameterCurve::closed() const {
  return ends.size() == 1 && ends.front().first == CurveTermination::kClosed;
}

namespace {

using Complex = std::complex<double>;

// The continuation of both halves of a curve from `start`, its points in
// curve order (the backward half reversed, then the forward half) with the
// events of both.
struct Halves {
  std::vector<CurvePoint> points;
  std::vector<int> events;
  std::vector<std::pair<CurveTermination, std::string>> ends;
};

Halves ContinueBothWays(const std::function<std::unique_ptr<CurveProblem>()>& make_problem,
                        const Eigen::VectorXd& start, int orient_index, const CurveOptions& options,
                        const std::function<CurveTestFunctions(CurveProblem*)>& make_tests) {
  auto first_problem = make_problem();
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  if (!first_problem->Evaluate(start, &F, &J))
    throw NumericalError("the defining system of the curve cannot be evaluated at its start");
  // "Forward" is towards increasing second parameter (or, where the curve
  // is normal to that axis, along the sum of the components).
  Eigen::VectorXd orientation = Eigen::VectorXd::Zero(start.size());
  orientation[orient_index] = 1.0;
  auto tangent = CurveTangent(J, orientation);
  if (!tangent) {
    orientation.setOnes();
    tangent = CurveTangent(J, orientation);
  }
  if (!tangent) throw NumericalError("the curve has no tangent at its start (a singular point)");
  Halves out;
  const Curve forward =
      ContinueCurve(first_problem.get(), start, *tangent, options, make_tests(first_problem.get()));
  Curve backward;
  const bool closed = forward.termination == CurveTermination::kClosed;
  if (!closed) {
    auto second_problem = make_problem();
    backward = ContinueCurve(second_problem.get(), start, -*tangent, options,
                             make_tests(second_problem.get()));
  }
  // Backward half reversed, without its start (the forward half's first).
  const int back = static_cast<int>(backward.points.size());
  std::vector<int> back_index(back, -1);
  for (int i = back - 1; i >= 1; --i) {
    back_index[i] = static_cast<int>(out.points.size());
    out.points.push_back(backward.points[i]);
  }
  for (int e : backward.events) out.events.push_back(back_index[e]);
  const int offset = static_cast<int>(out.points.size());
  for (const CurvePoint& p : forward.points) out.points.push_back(p);
  for (int e : forward.events) out.events.push_back(offset + e);
  std::sort(out.events.begin(), out.events.end());
  if (!closed) out.ends.push_back({backward.termination, backward.message});
  out.ends.push_back({forward.termination, forward.message});
  // Arclength from the first point of the whole curve.
  double s = 0.0;
  for (size_t i = 0; i < out.points.size(); ++i) {
    if (i > 0) s += (out.points[i].z - out.points[i - 1].z).norm();
    out.points[i].arclength = s;
  }
  return out;
}

CurveOptions Boxed(const TwoParameterOptions& o, int first_index, int second_index,
                   const std::string& first, const std::string& second) {
  CurveOptions c = o.curve;
  c.bounds.push_back({first_index, o.first_min, o.first_max, first});
  c.bounds.push_back({second_index, o.second_min, o.second_max, second});
  return c;
}

void CheckStart(double value, double lo, double hi, const std::string& name) {
  if (value < lo || value > hi)
    throw InputError(fmt::format("the start of the curve, {} = {}, lies outside its range [{}, {}]",
                                 name, value, lo, hi));
}

// A pair of the other eigenvalues with opposite sums that is complex: a
// genuine zero-Hopf or double-Hopf point, not a neutral saddle.
bool HasImaginaryPair(const Eigen::VectorXcd& others) {
  const double scale = 1.0 + others.cwiseAbs().maxCoeff();
  for (int j = 0; j < others.size(); ++j)
    if (others[j].imag() > 1e-8 * scale && std::abs(others[j].real()) <= 1e-6 * scale) return true;
  return false;
}

// l1 has a pole where a further eigenvalue reaches 0 (a zero-Hopf point:
// h11 = -A^-1 B(q, conj q)) or 2 i omega (a 1:2 double-Hopf point: h20 =
// (2 i omega - A)^-1 B(q, q)), and changes sign through it. A sign change of
// l1 over a step on which the ZH or HH test function also changes sign is
// that pole, not a generalised Hopf point, unless l1 was located at a zero
// there (as MatCont's singularity matrix requires the ZH and HH tests not
// to vanish at GH). `index` is the GH event in `halves`; the step is
// between the regular points before and after it.
bool IsPoleOfL1(const Halves& halves, int index) {
  const int n = static_cast<int>(halves.points.size());
  int before = index - 1, after = index + 1;
  while (before >= 0 && halves.points[before].event >= 0) --before;
  while (after < n && halves.points[after].event >= 0) ++after;
  if (before < 0 || after >= n) return false;
  const std::vector<double>& a = halves.points[before].tests;
  const std::vector<double>& b = halves.points[after].tests;
  const std::vector<double>& at = halves.points[index].tests;
  bool other_crossing = false;
  for (size_t k : {size_t{2}, size_t{3}})  // ZH, HH (kHopfCurveTests)
    if (k < a.size() && k < b.size() && std::isfinite(a[k]) && std::isfinite(b[k]) &&
        (a[k] > 0) != (b[k] > 0))
      other_crossing = true;
  if (!other_crossing) return false;
  const bool zero = halves.points[index].located && at.size() > 1 && std::isfinite(at[1]) &&
                    std::abs(at[1]) <= 1e-6 * std::max(std::abs(a[1]), std::abs(b[1]));
  return !zero;
}

// A test function that changes sign over a step without vanishing (through
// a pole): a note, not a point.
std::string PoleNote(const TwoParameterCurve& curve, CodimTwoType type, const OperatingPoint& where,
                     ParameterPair parameters, const std::string& why) {
  return fmt::format(
      "the {} test function changes sign near {} = {:.10g}, {} = {:.10g} without vanishing: {}",
      ToString(type), curve.first_name, where.p[parameters.first], curve.second_name,
      where.p[parameters.second], why);
}

CodimTwoPoint MakeCodimTwo(CodimTwoType type, int index, const CurvePoint& p) {
  CodimTwoPoint c;
  c.type = type;
  c.index = index;
  c.located = p.located;
  c.note = p.note;
  c.tests = p.tests;
  return c;
}

// The normal-form coefficients of the located point `c` at `point`
// (codim2.hpp, hopf_interactions.hpp); where they are not defined or not
// finite, a note that says why instead.
void AddNormalForm(const Model& model, const OperatingPoint& point, CodimTwoPoint* c) {
  std::vector<std::pair<std::string, double>> k;
  std::string degenerate;
  try {
    switch (c->type) {
      case CodimTwoType::kCusp:
        k = {{"c", ComputeCuspNormalForm(model, point).c}};
        break;
      case CodimTwoType::kBogdanovTakens: {
        const BogdanovTakensNormalForm bt = ComputeBogdanovTakensNormalForm(model, point);
        k = {{"a", bt.a}, {"b", bt.b}};
        break;
      }
      case CodimTwoType::kGeneralisedHopf: {
        const GeneralisedHopfNormalForm gh = ComputeGeneralisedHopfNormalForm(model, point);
        k = {{"l1", gh.l1}, {"l2", gh.l2}};
        break;
      }
      case CodimTwoType::kZeroHopf: {
        const ZeroHopfNormalForm z = ComputeZeroHopfNormalForm(model, point);
        k = {{"omega", z.omega}, {"b", z.b}, {"c", z.c}, {"s", static_cast<double>(z.s)}};
        if (z.s == 0)
          degenerate = "b c = 0: a degenerate zero-Hopf point (theta and E not defined)";
        else
          k.insert(k.end(), {{"theta", z.theta}, {"E", z.E}});
        break;
      }
      case CodimTwoType::kDoubleHopf: {
        const DoubleHopfNormalForm h = ComputeDoubleHopfNormalForm(model, point);
        k = {{"omega1", h.omega1}, {"omega2", h.omega2}, {"p11", h.p11},
             {"p12", h.p12},       {"p21", h.p21},       {"p22", h.p22}};
        if (h.p11 == 0.0 || h.p22 == 0.0)
          degenerate = "p11 p22 = 0: a degenerate double-Hopf point (theta, delta not defined)";
        else
          k.insert(k.end(), {{"theta", h.theta}, {"delta", h.delta}});
        if (h.resonance == 3)
          degenerate += fmt::format(
              "{}omega1 : omega2 = {:.6g}, near the strong resonance 3:1: the cubic normal form "
              "misses its resonant terms",
              degenerate.empty() ? "" : "; ", h.omega1 / h.omega2);
        break;
      }
    }
  } catch (const NumericalError& e) {
    degenerate = fmt::format("no normal form: {}", e.what());
    k.clear();
  }
  for (const auto& [name, value] : k)
    if (!std::isfinite(value)) {
      degenerate = fmt::format("no normal form: {} is not finite here", name);
      k.clear();
      break;
    }
  c->coefficients = std::move(k);
  if (!degenerate.empty()) c->note = c->note.empty() ? degenerate : c->note + "; " + degenerate;
}

}  // namespace

TwoParameterCurve ContinueFoldCurve(ModelPtr model, const OperatingPoint& at,
                                    ParameterPair parameters, const TwoParameterOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("two-parameter continuation: " + why);
  const ModelInfo& info = model->info();
  const int n = info.state_count();
  TwoParameterCurve curve;
  curve.kind = CodimOneKind::kFold;
  curve.parameters = parameters;
  curve.first_name = info.parameters.at(parameters.first).name;
  curve.second_name = info.parameters.at(parameters.second).name;
  CheckStart(at.p[parameters.first], options.first_min, options.first_max, curve.first_name);
  CheckStart(at.p[parameters.second], options.second_min, options.second_max, curve.second_name);
  curve.origin = fmt::format("the fold at {} = {:.10g}, {} = {:.10g}", curve.first_name,
                             at.p[parameters.first], curve.second_name, at.p[parameters.second]);
  auto make = [&]() -> std::unique_ptr<CurveProblem> {
    return std::make_unique<FoldCurveProblem>(model, at, parameters, at);
  };
  auto tests = [&](CurveProblem* problem) -> CurveTestFunctions {
    if (!options.detect_codim2) return {};
    auto* fold = static_cast<FoldCurveProblem*>(problem);
    return [fold](const Eigen::VectorXd& z, const Eigen::VectorXd&) {
      return FoldCurveTests(*fold, z);
    };
  };
  FoldCurveProblem packer(model, at, parameters, at);
  const Halves halves =
      ContinueBothWays(make, packer.Pack(at), n + 1,
                       Boxed(options, n, n + 1, curve.first_name, curve.second_name), tests);
  curve.ends = halves.ends;
  for (const CurvePoint& p : halves.points) {
    CurveSample s;
    s.point = packer.Unpack(p.z);
    s.first = p.z[n];
    s.second = p.z[n + 1];
    s.arclength = p.arclength;
    const Spectrum spectrum = ComputeSpectrum(StateJacobian(*model, s.point), false);
    s.eigenvalues = spectrum.eigenvalues;
    s.unstable_count = spectrum.unstable_count;
    try {
      s.fold = ComputeFoldNormalForm(*model, s.point, parameters.first);
    } catch (const NumericalError& e) {
      s.note = e.what();
    }
    curve.points.push_back(std::move(s));
  }
  for (int index : halves.events) {
    const CurvePoint& p = halves.points[index];
    const CodimTwoType type = kFoldCurveTests[p.event];
    // A test function through a pole (the cusp coefficient where a null
    // vector turns, say) marks no point.
    if (p.not_a_zero) {
      curve.notes.push_back(PoleNote(curve, type, packer.Unpack(p.z), parameters, p.note));
      continue;
    }
    const OperatingPoint& point = curve.points[index].point;
    if (type == CodimTwoType::kZeroHopf &&
        !HasImaginaryPair(OtherEigenvaluesOfFold(curve.points[index].eigenvalues)))
      continue;  // a neutral saddle: two real eigenvalues +-s, no bifurcation
    CodimTwoPoint c = MakeCodimTwo(type, index, p);
    // Coefficients only where the point is: elsewhere they are some other
    // point's.
    if (!c.located) {
      curve.codim2.push_back(std::move(c));
      continue;
    }
    AddNormalForm(*model, point, &c);
    curve.codim2.push_back(std::move(c));
  }
  return curve;
}

namespace {

// A Hopf curve from `at` with kappa and the eigenvector pair (r, l) that
// start the borders.
TwoParameterCurve HopfCurveFrom(ModelPtr model, const OperatingPoint& at, double kappa,
                                const Eigen::VectorXcd& r, const Eigen::VectorXcd& l,
                                int normalise_component, ParameterPair parameters,
                                const TwoParameterOptions& options, const std::string& what) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("two-parameter continuation: " + why);
  const ModelInfo& info = model->info();
  const int n = info.state_count();
  TwoParameterCurve curve;
  curve.kind = CodimOneKind::kHopf;
  curve.parameters = parameters;
  curve.first_name = info.parameters.at(parameters.first).name;
  curve.second_name = info.parameters.at(parameters.second).name;
  CheckStart(at.p[parameters.first], options.first_min, options.first_max, curve.first_name);
  CheckStart(at.p[parameters.second], options.second_min, options.second_max, curve.second_name);
  curve.origin = fmt::format("{} at {} = {:.10g}, {} = {:.10g}", what, curve.first_name,
                             at.p[parameters.first], curve.second_name, at.p[parameters.second]);
  auto make = [&]() -> std::unique_ptr<CurveProblem> {
    return std::make_unique<HopfCurveProblem>(model, at, parameters, at, r, l);
  };
  auto tests = [&](CurveProblem* problem) -> CurveTestFunctions {
    if (!options.detect_codim2) return {};
    auto* h = static_cast<HopfCurveProblem*>(problem);
    return [h](const Eigen::VectorXd& z, const Eigen::VectorXd&) { return HopfCurveTests(*h, z); };
  };
  HopfCurveProblem packer(model, at, parameters, at, r, l);
  const Halves halves =
      ContinueBothWays(make, packer.Pack(at, kappa), n + 1,
                       Boxed(options, n, n + 1, curve.first_name, curve.second_name), tests);
  curve.ends = halves.ends;
  for (const CurvePoint& p : halves.points) {
    CurveSample s;
    s.point = packer.Unpack(p.z);
    s.first = p.z[n];
    s.second = p.z[n + 1];
    s.arclength = p.arclength;
    s.kappa = HopfCurveProblem::Kappa(p.z);
    const Spectrum spectrum = ComputeSpectrum(StateJacobian(*model, s.point), false);
    s.eigenvalues = spectrum.eigenvalues;
    s.unstable_count = spectrum.unstable_count;
    if (s.kappa > 0) {
      try {
        HopfOptions ho;
        ho.refine = false;
        ho.normalise_component = normalise_component;
        s.hopf = ComputeHopfNormalForm(*model, s.point, parameters.first, ho);
      } catch (const NumericalError& e) {
        s.note = e.what();
      }
    } else {
      s.note = "a neutral saddle (two real eigenvalues +-s), not a Hopf point";
    }
    curve.points.push_back(std::move(s));
  }
  for (int index : halves.events) {
    const CurvePoint& p = halves.points[index];
    const CodimTwoType type = kHopfCurveTests[p.event];
    // l1 changes sign through a pole at a zero-Hopf point (where the normal
    // form has none): no generalised Hopf point there.
    if (p.not_a_zero) {
      curve.notes.push_back(PoleNote(curve, type, packer.Unpack(p.z), parameters, p.note));
      continue;
    }
    const CurveSample& sample = curve.points[index];
    if (type == CodimTwoType::kDoubleHopf &&
        !HasImaginaryPair(OtherEigenvaluesOfHopf(sample.eigenvalues, sample.kappa)))
      continue;  // the others hold a neutral saddle, no second Hopf pair
    if (type == CodimTwoType::kZeroHopf && sample.kappa <= 0) continue;
    if (type == CodimTwoType::kGeneralisedHopf && IsPoleOfL1(halves, index)) continue;
    CodimTwoPoint c = MakeCodimTwo(type, index, p);
    if (!c.located) {
      curve.codim2.push_back(std::move(c));
      continue;
    }
    AddNormalForm(*model, sample.point, &c);
    curve.codim2.push_back(std::move(c));
  }
  return curve;
}

}  // namespace

TwoParameterCurve ContinueHopfCurve(ModelPtr model, const HopfNormalForm& hopf,
                                    ParameterPair parameters, const TwoParameterOptions& options) {
  return HopfCurveFrom(std::move(model), hopf.point, hopf.omega * hopf.omega, hopf.r, hopf.l,
                       hopf.requested_component, parameters, options,
                       fmt::format("the Hopf point (omega = {:.8g})", hopf.omega));
}

TwoParameterCurve ContinueHopfCurveFromBogdanovTakens(ModelPtr model, const OperatingPoint& at,
                                                      ParameterPair parameters,
                                                      const TwoParameterOptions& options) {
  // At the double zero the two-dimensional null space of A^2 is spanned by
  // the Jordan chain (q0, q1), the left one by (p1, p0): they start the
  // borders, with kappa = 0.
  const BogdanovTakensNormalForm bt = ComputeBogdanovTakensNormalForm(*model, at);
  const Eigen::VectorXcd r = bt.q0.cast<std::complex<double>>() +
                             std::complex<double>(0, 1) * bt.q1.cast<std::complex<double>>();
  const Eigen::VectorXcd l = bt.p1.cast<std::complex<double>>() +
                             std::complex<double>(0, 1) * bt.p0.cast<std::complex<double>>();
  return HopfCurveFrom(std::move(model), at, 0.0, r, l, 0, parameters, options,
                       "the Bogdanov-Takens point");
}

}  // namespace bifctl
