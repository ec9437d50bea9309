#include "bifctl/twoparam/hopf_interactions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bifctl/linalg/normal_form_algebra.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

using Complex = std::complex<double>;
using Vector = Eigen::VectorXcd;

// A real vector from an eigenvector of a real eigenvalue (its phase turned
// so that its largest component is real and positive), of unit length.
Eigen::VectorXd RealUnit(const Vector& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  const Vector turned = v * (std::abs(v[largest]) / v[largest]);
  return turned.real().normalized();
}

// Indices of eigenvalues with Im > `minimum_frequency`, nearest the
// imaginary axis first, skipping `skip`.
std::vector<int> PairsNearestTheAxis(const Spectrum& s, double minimum_frequency, int skip) {
  std::vector<int> pairs;
  for (int j = 0; j < s.eigenvalues.size(); ++j)
    if (j != skip && s.eigenvalues[j].imag() > minimum_frequency) pairs.push_back(j);
  std::sort(pairs.begin(), pairs.end(), [&](int a, int b) {
    return std::abs(s.eigenvalues[a].real()) < std::abs(s.eigenvalues[b].real());
  });
  return pairs;
}

// A ratio that is zero where the denominator is (the point is then
// degenerate, and says so through its sign or case).
double Ratio(double numerator, double denominator) {
  return denominator != 0.0 ? numerator / denominator : 0.0;
}

int Sign(double v) { return (v > 0) - (v < 0); }

// How many eigenvalues have |Re| within `axis`.
int OnTheAxis(const Spectrum& s, double axis) {
  int count = 0;
  for (const auto& lambda : s.eigenvalues) count += std::abs(lambda.real()) <= axis;
  return count;
}

}  // namespace

ZeroHopfNormalForm ComputeZeroHopfNormalForm(const Model& model, const OperatingPoint& at) {
  const Eigen::MatrixXd J = StateJacobian(model, at);
  const Spectrum s = ComputeSpectrum(J);
  const double frequency_floor = 1e-8 * s.scale;
  int k0 = 0;
  for (int j = 1; j < s.eigenvalues.size(); ++j)
    if (std::abs(s.eigenvalues[j]) < std::abs(s.eigenvalues[k0])) k0 = j;
  // Located points are on the axis to far better than this.
  const double axis = 1e-6 * s.scale;
  if (std::abs(s.eigenvalues[k0]) > axis)
    throw NumericalError(
        fmt::format("no eigenvalue at zero (the nearest is {:.3e}): not a zero-Hopf point",
                    std::abs(s.eigenvalues[k0])));
  const std::vector<int> pairs = PairsNearestTheAxis(s, frequency_floor, k0);
  if (pairs.empty() || std::abs(s.eigenvalues[pairs.front()].real()) > axis)
    throw NumericalError(
        "no pair of imaginary eigenvalues beside the zero one: not a zero-Hopf point");
  const int k1 = pairs.front();
  if (OnTheAxis(s, axis) > 3)
    throw NumericalError(
        "more than a zero eigenvalue and one imaginary pair on the axis: a point of higher "
        "codimension");
  ZeroHopfNormalForm z;
  z.omega = s.eigenvalues[k1].imag();
  const Complex iw(0.0, z.omega);
  z.q0 = RealUnit(s.right.col(k0));
  z.p0 = RealUnit(s.left.row(k0).transpose());
  z.p0 /= z.p0.dot(z.q0);
  NormalisedEigenvectorPair(s, k1, &z.q1, &z.p1);

  const StateForms forms(model, at);
  const Eigen::MatrixXcd A = J.cast<Complex>();
  const Vector q0 = z.q0.cast<Complex>(), p0 = z.p0.cast<Complex>();
  const Vector& q1 = z.q1;
  const Vector q1b = q1.conjugate();
  auto project0 = [&](const Vector& v) { return p0.dot(v); };  // p0^T v (p0 real)
  auto project1 = [&](const Vector& v) { return z.p1.dot(v); };

  // Second order: the coefficients and the quadratic terms of the centre
  // manifold, h_jkl for w0^j w1^k conj(w1)^l.
  const Vector b00 = forms.B(q0, q0), b01 = forms.B(q0, q1), b11b = forms.B(q1, q1b);
  z.g200 = project0(b00).real();
  // A projection is zero within rounding when it is that small against the
  // size of what was projected: b or c is then zero (a degenerate point),
  // not a number whose sign and ratios mean something.
  const double rounding = 1e-10 * z.p0.norm();
  if (std::abs(z.g200) <= rounding * b00.norm()) z.g200 = 0.0;
  z.g110 = project1(b01);
  z.g011 = project0(b11b).real();
  if (std::abs(z.g011) <= rounding * b11b.norm()) z.g011 = 0.0;
  const Vector h200 = BorderedResolvent(A, 0.0, q0, p0, b00 - z.g200 * q0);
  const Vector h110 = BorderedResolvent(A, iw, q1, z.p1, b01 - z.g110 * q1);
  const Vector h011 = BorderedResolvent(A, 0.0, q0, p0, b11b - z.g011 * q0);
  const Vector h020 = Resolvent(A, 2.0 * iw, forms.B(q1, q1));
  const Vector h110b = h110.conjugate();

  // Third order.
  z.g300 = project0(forms.C(q0, q0, q0) + 3.0 * forms.B(q0, h200)).real();
  z.g111 =
      project0(forms.C(q0, q1, q1b) + forms.B(q0, h011) + forms.B(q1, h110b) + forms.B(q1b, h110))
          .real();
  z.g210 = project1(forms.C(q0, q0, q1) + forms.B(q1, h200) + 2.0 * forms.B(q0, h110));
  z.g021 = project1(forms.C(q1, q1, q1b) + 2.0 * forms.B(q1, h011) + forms.B(q1b, h020));

  // Gavrilov's normal form and its invariants.
  z.b = z.g200 / 2.0;
  z.c = z.g011;
  if (z.g200 != 0.0 && z.g011 != 0.0) {
    z.d = z.g110 - iw * z.g300 / (3.0 * z.g200);
    z.e = (z.g210 / 2.0 +
           z.g110 * (z.g021.real() / (2.0 * z.g011) - z.g300 / (2.0 * z.g200) +
                     z.g111 / (2.0 * z.g011)) -
           z.g021 * z.g200 / (4.0 * z.g011))
              .real();
  }
  z.s = Sign(z.b) * Sign(z.c);
  z.theta = Ratio(z.d.real(), z.b);
  z.E = Ratio(z.e, z.b * z.b);
  return z;
}

DoubleHopfNormalForm ComputeDoubleHopfNormalForm(const Model& model, const OperatingPoint& at) {
  const Eigen::MatrixXd J = StateJacobian(model, at);
  const Spectrum s = ComputeSpectrum(J);
  const std::vector<int> pairs = PairsNearestTheAxis(s, 1e-8 * s.scale, -1);
  if (pairs.size() < 2)
    throw NumericalError("fewer than two pairs of imaginary eigenvalues: not a double-Hopf point");
  const double axis = 1e-6 * s.scale;
  if (std::abs(s.eigenvalues[pairs[1]].real()) > axis)
    throw NumericalError(fmt::format(
        "the second pair is off the imaginary axis (real part {:.3e}): not a double-Hopf point",
        s.eigenvalues[pairs[1]].real()));
  if (OnTheAxis(s, axis) > 4)
    throw NumericalError(
        "more than two imaginary pairs on the axis (or a zero eigenvalue beside them): a point "
        "of higher codimension");
  int k1 = pairs[0], k2 = pairs[1];
  if (s.eigenvalues[k1].imag() < s.eigenvalues[k2].imag()) std::swap(k1, k2);
  DoubleHopfNormalForm h;
  h.omega1 = s.eigenvalues[k1].imag();
  h.omega2 = s.eigenvalues[k2].imag();
  const double ratio = h.omega1 / h.omega2;
  for (int k = 1; k <= 3; ++k)
    if (std::abs(ratio - k) < 1e-3 * k) h.resonance = k;
  if (h.resonance == 1 || h.resonance == 2)
    throw NumericalError(fmt::format(
        "the frequencies {:.8g} and {:.8g} are in 1:{} resonance: the double-Hopf normal form "
        "is not defined there",
        h.omega2, h.omega1, h.resonance));
  NormalisedEigenvectorPair(s, k1, &h.q1, &h.p1);
  NormalisedEigenvectorPair(s, k2, &h.q2, &h.p2);
  const Complex iw1(0.0, h.omega1), iw2(0.0, h.omega2);

  const StateForms forms(model, at);
  const Eigen::MatrixXcd A = J.cast<Complex>();
  const Vector &q1 = h.q1, &q2 = h.q2;
  const Vector q1b = q1.conjugate(), q2b = q2.conjugate();
  // The quadratic terms of the centre manifold, h_jklm for
  // w1^j conj(w1)^k w2^l conj(w2)^m: none of these shifts is an eigenvalue.
  const Vector h1100 = Resolvent(A, 0.0, forms.B(q1, q1b));
  const Vector h2000 = Resolvent(A, 2.0 * iw1, forms.B(q1, q1));
  const Vector h1010 = Resolvent(A, iw1 + iw2, forms.B(q1, q2));
  const Vector h1001 = Resolvent(A, iw1 - iw2, forms.B(q1, q2b));
  const Vector h0020 = Resolvent(A, 2.0 * iw2, forms.B(q2, q2));
  const Vector h0011 = Resolvent(A, 0.0, forms.B(q2, q2b));
  const Vector h1001b = h1001.conjugate();

  const Vector n2100 = 2.0 * forms.B(h1100, q1) + forms.B(h2000, q1b) + forms.C(q1, q1, q1b);
  h.g2100 = h.p1.dot(n2100);
  h.g1011 = h.p1.dot(forms.B(h0011, q1) + forms.B(h1001, q2) + forms.B(h1010, q2b) +
                     forms.C(q1, q2, q2b));
  h.g1110 = h.p2.dot(forms.B(h1001b, q1) + forms.B(h1010, q1b) + forms.B(h1100, q2) +
                     forms.C(q1, q1b, q2));
  const Vector n0021 = 2.0 * forms.B(h0011, q2) + forms.B(h0020, q2b) + forms.C(q2, q2, q2b);
  h.g0021 = h.p2.dot(n0021);
  // The first Lyapunov coefficients of the two pairs divide: zero within
  // rounding against the size of what was projected is zero (degenerate).
  if (std::abs(h.g2100.real()) <= 1e-10 * h.p1.norm() * n2100.norm()) h.g2100.real(0.0);
  if (std::abs(h.g0021.real()) <= 1e-10 * h.p2.norm() * n0021.norm()) h.g0021.real(0.0);
  h.p11 = h.g2100.real() / 2.0;
  h.p12 = h.g1011.real();
  h.p21 = h.g1110.real();
  h.p22 = h.g0021.real() / 2.0;
  h.theta = Ratio(h.p12, h.p22);
  h.delta = Ratio(h.p21, h.p11);
  return h;
}

}  // namespace bifctl
