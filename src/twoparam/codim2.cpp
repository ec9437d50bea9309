#include "bifctl/twoparam/codim2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/linalg/normal_form_algebra.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

using Complex = std::complex<double>;

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

// prod_{j<k} (lambda_j + lambda_k), each factor scaled to stay bounded:
// real for a set closed under conjugation, zero where two of them are
// opposite (a pair on the imaginary axis, or a neutral saddle).
double PairSumProduct(const Eigen::VectorXcd& values) {
  Complex product = 1.0;
  for (int j = 0; j < values.size(); ++j)
    for (int k = j + 1; k < values.size(); ++k)
      product *= (values[j] + values[k]) / (1.0 + std::abs(values[j]) + std::abs(values[k]));
  return product.real();
}

double ScaledProduct(const Eigen::VectorXcd& values) {
  Complex product = 1.0;
  for (int j = 0; j < values.size(); ++j) product *= values[j] / (1.0 + std::abs(values[j]));
  return product.real();
}

Eigen::VectorXcd Without(const Eigen::VectorXcd& values, std::vector<int> removed) {
  std::vector<Complex> kept;
  for (int j = 0; j < values.size(); ++j)
    if (std::find(removed.begin(), removed.end(), j) == removed.end()) kept.push_back(values[j]);
  return Eigen::Map<Eigen::VectorXcd>(kept.data(), kept.size());
}

int Nearest(const Eigen::VectorXcd& values, Complex target, int skip = -1) {
  int best = -1;
  for (int j = 0; j < values.size(); ++j) {
    if (j == skip) continue;
    if (best < 0 || std::abs(values[j] - target) < std::abs(values[best] - target)) best = j;
  }
  return best;
}

Eigen::VectorXd B(const Model& model, const OperatingPoint& at, const Eigen::VectorXd& a,
                  const Eigen::VectorXd& b) {
  return Derivative(model, at, Direction::State(a.cast<Complex>()),
                    Direction::State(b.cast<Complex>()))
      .real();
}

// The solution of [M border; row^T 0] [x; s] = [rhs; 0].
Eigen::VectorXd BorderedSolve(const Eigen::MatrixXd& M, const Eigen::VectorXd& border,
                              const Eigen::VectorXd& row, const Eigen::VectorXd& rhs) {
  const int n = static_cast<int>(M.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 1, n + 1);
  K.topLeftCorner(n, n) = M;
  K.topRightCorner(n, 1) = border;
  K.bottomLeftCorner(1, n) = row.transpose();
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n + 1);
  r.head(n) = rhs;
  return K.partialPivLu().solve(r).head(n);
}

}  // namespace

std::string ToString(CodimTwoType t) {
  switch (t) {
    case CodimTwoType::kBogdanovTakens:
      return "BT";
    case CodimTwoType::kCusp:
      return "CP";
    case CodimTwoType::kGeneralisedHopf:
      return "GH";
    case CodimTwoType::kZeroHopf:
      return "ZH";
    case CodimTwoType::kDoubleHopf:
      return "HH";
  }
  return "";
}

std::optional<CodimTwoType> CodimTwoTypeFromString(const std::string& s) {
  for (CodimTwoType t :
       {CodimTwoType::kBogdanovTakens, CodimTwoType::kCusp, CodimTwoType::kGeneralisedHopf,
        CodimTwoType::kZeroHopf, CodimTwoType::kDoubleHopf})
    if (ToString(t) == s) return t;
  return std::nullopt;
}

const std::vector<CodimTwoType> kFoldCurveTests = {CodimTwoType::kBogdanovTakens,
                                                   CodimTwoType::kCusp, CodimTwoType::kZeroHopf};
const std::vector<CodimTwoType> kHopfCurveTests = {
    CodimTwoType::kBogdanovTakens, CodimTwoType::kGeneralisedHopf, CodimTwoType::kZeroHopf,
    CodimTwoType::kDoubleHopf};

Eigen::VectorXcd OtherEigenvaluesOfFold(const Eigen::VectorXcd& eigenvalues) {
  return Without(eigenvalues, {Nearest(eigenvalues, 0.0)});
}

Eigen::VectorXcd OtherEigenvaluesOfHopf(const Eigen::VectorXcd& eigenvalues, double kappa) {
  const Complex root = kappa >= 0 ? Complex(0, std::sqrt(kappa)) : Complex(std::sqrt(-kappa), 0);
  const int first = Nearest(eigenvalues, root);
  const int second = Nearest(eigenvalues, kappa >= 0 ? std::conj(root) : -root, first);
  return Without(eigenvalues, {first, second});
}

std::vector<double> FoldCurveTests(const FoldCurveProblem& problem, const Eigen::VectorXd& z) {
  std::vector<double> tests(kFoldCurveTests.size(), kUndefined);
  const auto null = problem.Null(z);
  if (!null || null->v.norm() == 0 || null->w.norm() == 0) return tests;
  const Eigen::VectorXd v = null->v.normalized(), w = null->w.normalized();
  const OperatingPoint at = problem.Unpack(z);
  tests[0] = w.dot(v);
  tests[1] = w.dot(B(problem.model(), at, v, v));
  const Spectrum s = ComputeSpectrum(StateJacobian(problem.model(), at), false);
  tests[2] = PairSumProduct(OtherEigenvaluesOfFold(s.eigenvalues));
  return tests;
}

std::vector<double> HopfCurveTests(const HopfCurveProblem& problem, const Eigen::VectorXd& z) {
  std::vector<double> tests(kHopfCurveTests.size(), kUndefined);
  const double kappa = HopfCurveProblem::Kappa(z);
  const OperatingPoint at = problem.Unpack(z);
  tests[0] = kappa;
  const Spectrum s = ComputeSpectrum(StateJacobian(problem.model(), at), false);
  const Eigen::VectorXcd others = OtherEigenvaluesOfHopf(s.eigenvalues, kappa);
  tests[2] = ScaledProduct(others);
  tests[3] = PairSumProduct(others);
  if (kappa > 0) {
    try {
      HopfOptions options;
      options.refine = false;
      tests[1] = ComputeHopfNormalForm(problem.model(), at, problem.parameters().first, options).l1;
    } catch (const NumericalError&) {
      // No simple Hopf point here (a zero or repeated eigenvalue beside it).
    }
  }
  return tests;
}

CuspNormalForm ComputeCuspNormalForm(const Model& model, const OperatingPoint& at) {
  const Eigen::MatrixXd A = StateJacobian(model, at);
  const int n = static_cast<int>(A.rows());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  CuspNormalForm c;
  c.q = svd.matrixV().col(n - 1);
  c.p = svd.matrixU().col(n - 1);
  c.p /= c.p.dot(c.q);
  const Eigen::VectorXd bqq = B(model, at, c.q, c.q);
  // h2 = -A^INV B(q, q): A h2 = -B(q,q) (B(q,q) is in the range of A at a
  // cusp, p^T B(q,q) = 0) with q^T h2 = 0.
  const Eigen::VectorXd h2 = BorderedSolve(A, c.p, c.q, -bqq);
  const Eigen::VectorXd cqqq =
      Derivative(model, at, Direction::State(c.q.cast<Complex>()),
                 Direction::State(c.q.cast<Complex>()), Direction::State(c.q.cast<Complex>()))
          .real();
  c.c = c.p.dot(cqqq + 3.0 * B(model, at, c.q, h2)) / 6.0;
  return c;
}

BogdanovTakensNormalForm ComputeBogdanovTakensNormalForm(const Model& model,
                                                         const OperatingPoint& at) {
  const Eigen::MatrixXd A = StateJacobian(model, at);
  const int n = static_cast<int>(A.rows());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  BogdanovTakensNormalForm bt;
  bt.q0 = svd.matrixV().col(n - 1);
  bt.p1 = svd.matrixU().col(n - 1);
  // A q1 = q0 with q0^T q1 = 0; then p1^T q1 = 1; A^T p0 = p1 with
  // q1^T p0 = 0, which makes p0^T q0 = p1^T q1 = 1.
  bt.q1 = BorderedSolve(A, bt.p1, bt.q0, bt.q0);
  bt.p1 /= bt.p1.dot(bt.q1);
  bt.p0 = BorderedSolve(A.transpose(), bt.q0, bt.q1, bt.p1);
  const Eigen::VectorXd b00 = B(model, at, bt.q0, bt.q0);
  bt.a = 0.5 * bt.p1.dot(b00);
  bt.b = bt.p0.dot(b00) + bt.p1.dot(B(model, at, bt.q0, bt.q1));
  return bt;
}

GeneralisedHopfNormalForm ComputeGeneralisedHopfNormalForm(const Model& model,
                                                           const OperatingPoint& at) {
  const Eigen::MatrixXd J = StateJacobian(model, at);
  const int n = static_cast<int>(J.rows());
  const Spectrum s = ComputeSpectrum(J);
  int k = -1;
  for (int j = 0; j < n; ++j) {
    if (s.eigenvalues[j].imag() <= 0) continue;
    if (k < 0 || std::abs(s.eigenvalues[j].real()) < std::abs(s.eigenvalues[k].real())) k = j;
  }
  if (k < 0) throw NumericalError("no complex eigenvalue pair: not a generalised Hopf point");
  GeneralisedHopfNormalForm g;
  g.omega = s.eigenvalues[k].imag();
  const Complex iw(0.0, g.omega);
  NormalisedEigenvectorPair(s, k, &g.q, &g.p);
  const StateForms f(model, at);
  auto inner = [&](const Eigen::VectorXcd& v) { return g.p.dot(v); };  // conj(p)^T v
  const Eigen::MatrixXcd A = J.cast<Complex>();
  const Eigen::VectorXcd& q = g.q;
  const Eigen::VectorXcd qb = q.conjugate();
  const Eigen::VectorXcd h20 = Resolvent(A, 2.0 * iw, f.B(q, q));
  const Eigen::VectorXcd h11 = Resolvent(A, 0.0, f.B(q, qb));  // -A^-1 B(q, conj q)
  const Eigen::VectorXcd h20b = h20.conjugate();
  const Eigen::VectorXcd n21 = f.C(q, q, qb) + f.B(qb, h20) + 2.0 * f.B(q, h11);
  g.g21 = inner(n21);
  const Eigen::VectorXcd h30 = Resolvent(A, 3.0 * iw, f.C(q, q, q) + 3.0 * f.B(q, h20));
  // (i omega - A) h21 = n21 - G21 q with <p, h21> = 0.
  const Eigen::VectorXcd h21 = BorderedResolvent(A, iw, q, g.p, n21 - g.g21 * q);
  const Eigen::VectorXcd h21b = h21.conjugate();
  const Eigen::VectorXcd h31 =
      Resolvent(A, 2.0 * iw,
                f.D(q, q, q, qb) + 3.0 * f.C(q, q, h11) + 3.0 * f.C(q, qb, h20) +
                    3.0 * f.B(h20, h11) + f.B(qb, h30) + 3.0 * f.B(q, h21) - 3.0 * g.g21 * h20);
  const Eigen::VectorXcd h22 =
      Resolvent(A, 0.0,
                f.D(q, q, qb, qb) + 4.0 * f.C(q, qb, h11) + f.C(qb, qb, h20) + f.C(q, q, h20b) +
                    2.0 * f.B(h11, h11) + 2.0 * f.B(q, h21b) + 2.0 * f.B(qb, h21) + f.B(h20b, h20));
  g.g32 = inner(f.E(q, q, q, qb, qb) + f.D(q, q, q, h20b) + 3.0 * f.D(q, qb, qb, h20) +
                6.0 * f.D(q, q, qb, h11) + f.C(qb, qb, h30) + 3.0 * f.C(q, q, h21b) +
                6.0 * f.C(q, qb, h21) + 3.0 * f.C(q, h20b, h20) + 6.0 * f.C(q, h11, h11) +
                6.0 * f.C(qb, h20, h11) + 2.0 * f.B(qb, h31) + 3.0 * f.B(q, h22) + f.B(h20b, h30) +
                3.0 * f.B(h21b, h20) + 6.0 * f.B(h11, h21));
  g.l1 = g.g21.real() / (2.0 * g.omega);
  g.l2 = g.g32.real() / (12.0 * g.omega);
  return g;
}

}  // namespace bifctl
