// Truncated multivariate Taylor arithmetic with K nilpotent directions
// (e_i^2 = 0). A Jet<T, K> stores one coefficient per subset of the K
// directions; seeding x = x0 + sum_i e_i v_i and evaluating f gives
// D^K f[v_1, ..., v_K] exactly as the coefficient of e_1...e_K. K = 1 is a dual
// number (Jacobian columns), K = 3 with complex T gives the trilinear form C0.
//
// The base point (coefficient 0) must be real: elementary functions are
// expanded around its real part. Directions may be complex.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <type_traits>

namespace bifctl {

template <class T, int K>
class Jet {
 public:
  static constexpr int kDirections = K;
  static constexpr int kSize = 1 << K;
  using Scalar = T;

  Jet() { c_.fill(T(0)); }
  Jet(double value) {  // NOLINT: implicit, so constants mix with jets
    c_.fill(T(0));
    c_[0] = T(value);
  }
  static Jet Constant(const T& value) {
    Jet j;
    j.c_[0] = value;
    return j;
  }

  T& operator[](int mask) { return c_[mask]; }
  const T& operator[](int mask) const { return c_[mask]; }
  // Real part of the base value; elementary functions expand around it.
  double base() const {
    if constexpr (std::is_same_v<T, double>) {
      return c_[0];
    } else {
      return c_[0].real();
    }
  }
  // Coefficient of e_1 e_2 ... e_K: the K-th mixed directional derivative.
  const T& top() const { return c_[kSize - 1]; }

  Jet& operator+=(const Jet& o) {
    for (int m = 0; m < kSize; ++m) c_[m] += o.c_[m];
    return *this;
  }
  Jet& operator-=(const Jet& o) {
    for (int m = 0; m < kSize; ++m) c_[m] -= o.c_[m];
    return *this;
  }
  Jet& operator*=(double s) {
    for (auto& v : c_) v *= s;
    return *this;
  }

  friend Jet operator+(Jet a, const Jet& b) { return a += b; }
  friend Jet operator-(Jet a, const Jet& b) { return a -= b; }
  friend Jet operator-(Jet a) {
    for (auto& v : a.c_) v = -v;
    return a;
  }
  friend Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    for (int m = 0; m < kSize; ++m) {
      // Sum over all splits of the subset m into two disjoint parts.
      T acc = a.c_[0] * b.c_[m];
      for (int s = m; s > 0; s = (s - 1) & m) acc += a.c_[s] * b.c_[m ^ s];
      r.c_[m] = acc;
    }
    return r;
  }
  friend Jet operator*(Jet a, double s) { return a *= s; }
  friend Jet operator*(double s, Jet a) { return a *= s; }

 private:
  std::array<T, kSize> c_;
};

namespace jet_detail {

// g(a) for a = a0 + n with n nilpotent, given the Taylor coefficients
// d[k] = g^(k)(a0) / k!, k = 0..K.
template <class T, int K>
Jet<T, K> Lift(const Jet<T, K>& a, const std::array<double, K + 1>& d) {
  Jet<T, K> n = a;
  n[0] = T(0);
  Jet<T, K> r(d[K]);
  for (int k = K - 1; k >= 0; --k) {
    r = r * n;
    r[0] += T(d[k]);
  }
  return r;
}

// Taylor coefficients from derivative values g^(k)(a0).
template <int K, class F>
std::array<double, K + 1> Coefficients(F derivative) {
  std::array<double, K + 1> d{};
  double factorial = 1.0;
  for (int k = 0; k <= K; ++k) {
    if (k > 0) factorial *= k;
    d[k] = derivative(k) / factorial;
  }
  return d;
}

// Univariate Taylor series c[0] + c[1] t + ... + c[K] t^K (real), for the
// coefficients of the functions whose derivatives have no short closed form
// at every order (tan, tanh, sqrt, asin, acos, atan) in jets of more than
// three directions.
template <int K>
using Series = std::array<double, K + 1>;

template <int K>
Series<K> Multiply(const Series<K>& a, const Series<K>& b) {
  Series<K> c{};
  for (int k = 0; k <= K; ++k)
    for (int j = 0; j <= k; ++j) c[k] += a[j] * b[k - j];
  return c;
}

template <int K>
Series<K> Divide(const Series<K>& a, const Series<K>& b) {
  Series<K> c{};
  for (int k = 0; k <= K; ++k) {
    double v = a[k];
    for (int j = 1; j <= k; ++j) v -= b[j] * c[k - j];
    c[k] = v / b[0];
  }
  return c;
}

// a^e for a[0] > 0, from a y' = e a' y.
template <int K>
Series<K> Power(const Series<K>& a, double e) {
  Series<K> y{};
  y[0] = std::pow(a[0], e);
  for (int k = 1; k <= K; ++k) {
    double v = 0.0;
    for (int j = 1; j <= k; ++j) v += (e * j - (k - j)) * a[j] * y[k - j];
    y[k] = v / (k * a[0]);
  }
  return y;
}

// The antiderivative with the given constant term.
template <int K>
Series<K> Integrate(const Series<K>& a, double constant) {
  Series<K> c{};
  c[0] = constant;
  for (int k = 1; k <= K; ++k) c[k] = a[k - 1] / k;
  return c;
}

// The series of x0 + t, and of a function from its derivatives at x0.
template <int K>
Series<K> Variable(double x0) {
  Series<K> s{};
  s[0] = x0;
  if constexpr (K >= 1) s[1] = 1.0;
  return s;
}

template <int K, class F>
Series<K> FromDerivatives(F derivative) {
  return Coefficients<K>(derivative);
}

}  // namespace jet_detail

template <class T, int K>
Jet<T, K> reciprocal(const Jet<T, K>& a) {
  const double x = a.base();
  return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                            // d^k/dx^k (1/x) = (-1)^k k! / x^(k+1)
                            double f = 1.0;
                            for (int i = 2; i <= k; ++i) f *= i;
                            return ((k % 2) ? -f : f) / std::pow(x, k + 1);
                          }));
}

template <class T, int K>
Jet<T, K> operator/(const Jet<T, K>& a, const Jet<T, K>& b) {
  return a * reciprocal(b);
}

#define BIFCTL_JET_UNARY(NAME, ...)                                       \
  template <class T, int K>                                               \
  Jet<T, K> NAME(const Jet<T, K>& a) {                                    \
    const double x = a.base();                                            \
    return jet_detail::Lift(a, jet_detail::Coefficients<K>(__VA_ARGS__)); \
  }

BIFCTL_JET_UNARY(exp, [x](int) { return std::exp(x); })
BIFCTL_JET_UNARY(log, [x](int k) {
  if (k == 0) return std::log(x);
  double f = 1.0;
  for (int i = 2; i < k; ++i) f *= i;  // (k-1)!
  return ((k % 2) ? f : -f) / std::pow(x, k);
})
BIFCTL_JET_UNARY(sin, [x](int k) {
  const double v[4] = {std::sin(x), std::cos(x), -std::sin(x), -std::cos(x)};
  return v[k % 4];
})
BIFCTL_JET_UNARY(cos, [x](int k) {
  const double v[4] = {std::cos(x), -std::sin(x), -std::cos(x), std::sin(x)};
  return v[k % 4];
})
BIFCTL_JET_UNARY(sinh, [x](int k) { return (k % 2) ? std::cosh(x) : std::sinh(x); })
BIFCTL_JET_UNARY(cosh, [x](int k) { return (k % 2) ? std::sinh(x) : std::cosh(x); })
// tan, tanh, sqrt, asin, acos, atan: closed forms of the first three
// derivatives (as before, so that jets of up to three directions round the
// same as ever), Taylor series arithmetic for jets of more directions.
namespace jet_detail {

template <int K>
Series<K> SinSeries(double x) {
  return FromDerivatives<K>([x](int k) {
    const double v[4] = {std::sin(x), std::cos(x), -std::sin(x), -std::cos(x)};
    return v[k % 4];
  });
}
template <int K>
Series<K> CosSeries(double x) {
  return FromDerivatives<K>([x](int k) {
    const double v[4] = {std::cos(x), -std::sin(x), -std::cos(x), std::sin(x)};
    return v[k % 4];
  });
}
template <int K>
Series<K> SinhSeries(double x) {
  return FromDerivatives<K>([x](int k) { return (k % 2) ? std::cosh(x) : std::sinh(x); });
}
template <int K>
Series<K> CoshSeries(double x) {
  return FromDerivatives<K>([x](int k) { return (k % 2) ? std::sinh(x) : std::cosh(x); });
}
// 1 -+ (x + t)^2.
template <int K>
Series<K> OneMinusSquare(double x, double sign) {
  const Series<K> t = Variable<K>(x);
  Series<K> s = Multiply<K>(t, t);
  for (double& c : s) c *= sign;
  s[0] += 1.0;
  return s;
}

}  // namespace jet_detail

template <class T, int K>
Jet<T, K> tan(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                              const double t = std::tan(x), s = 1.0 + t * t;
                              const double v[4] = {t, s, 2.0 * t * s, s * (2.0 + 6.0 * t * t)};
                              return v[k];
                            }));
  } else {
    return jet_detail::Lift(
        a, jet_detail::Divide<K>(jet_detail::SinSeries<K>(x), jet_detail::CosSeries<K>(x)));
  }
}

template <class T, int K>
Jet<T, K> tanh(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                              const double t = std::tanh(x), s = 1.0 - t * t;
                              const double v[4] = {t, s, -2.0 * t * s, s * (6.0 * t * t - 2.0)};
                              return v[k];
                            }));
  } else {
    return jet_detail::Lift(
        a, jet_detail::Divide<K>(jet_detail::SinhSeries<K>(x), jet_detail::CoshSeries<K>(x)));
  }
}

template <class T, int K>
Jet<T, K> sqrt(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(
        a, jet_detail::Coefficients<K>([x](int k) {
          const double s = std::sqrt(x);
          const double v[4] = {s, 0.5 / s, -0.25 / (s * x), 0.375 / (s * x * x)};
          return v[k];
        }));
  } else {
    return jet_detail::Lift(a, jet_detail::Power<K>(jet_detail::Variable<K>(x), 0.5));
  }
}

template <class T, int K>
Jet<T, K> asin(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                              const double w = 1.0 - x * x, s = std::sqrt(w);
                              const double v[4] = {std::asin(x), 1.0 / s, x / (w * s),
                                                   (1.0 + 2.0 * x * x) / (w * w * s)};
                              return v[k];
                            }));
  } else {
    // asin' = (1 - x^2)^(-1/2).
    return jet_detail::Lift(
        a, jet_detail::Integrate<K>(
               jet_detail::Power<K>(jet_detail::OneMinusSquare<K>(x, -1.0), -0.5), std::asin(x)));
  }
}

template <class T, int K>
Jet<T, K> acos(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                              const double w = 1.0 - x * x, s = std::sqrt(w);
                              const double v[4] = {std::acos(x), -1.0 / s, -x / (w * s),
                                                   -(1.0 + 2.0 * x * x) / (w * w * s)};
                              return v[k];
                            }));
  } else {
    jet_detail::Series<K> rate = jet_detail::Power<K>(jet_detail::OneMinusSquare<K>(x, -1.0), -0.5);
    for (double& c : rate) c = -c;
    return jet_detail::Lift(a, jet_detail::Integrate<K>(rate, std::acos(x)));
  }
}

template <class T, int K>
Jet<T, K> atan(const Jet<T, K>& a) {
  const double x = a.base();
  if constexpr (K <= 3) {
    return jet_detail::Lift(a, jet_detail::Coefficients<K>([x](int k) {
                              const double w = 1.0 + x * x;
                              const double v[4] = {std::atan(x), 1.0 / w, -2.0 * x / (w * w),
                                                   (6.0 * x * x - 2.0) / (w * w * w)};
                              return v[k];
                            }));
  } else {
    // atan' = 1 / (1 + x^2).
    jet_detail::Series<K> one{};
    one[0] = 1.0;
    return jet_detail::Lift(
        a, jet_detail::Integrate<K>(
               jet_detail::Divide<K>(one, jet_detail::OneMinusSquare<K>(x, +1.0)), std::atan(x)));
  }
}

// |x| = sign(x) x near x != 0; at x = 0 the derivative is taken as 0.
BIFCTL_JET_UNARY(abs, [x](int k) {
  if (k == 0) return std::abs(x);
  if (k == 1) return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  return 0.0;
})

#undef BIFCTL_JET_UNARY

// x^c for a real constant exponent (x > 0 unless c is an integer; use
// ipow for integers so that x = 0 is exact).
template <class T, int K>
Jet<T, K> pow(const Jet<T, K>& a, double c) {
  const double x = a.base();
  return jet_detail::Lift(a, jet_detail::Coefficients<K>([x, c](int k) {
                            double f = 1.0;
                            for (int i = 0; i < k; ++i) f *= (c - i);
                            return f * std::pow(x, c - k);
                          }));
}

template <class T, int K>
Jet<T, K> ipow(const Jet<T, K>& a, int n) {
  if (n < 0) return reciprocal(ipow(a, -n));
  Jet<T, K> result(1.0), base = a;
  while (n > 0) {
    if (n & 1) result = result * base;
    n >>= 1;
    if (n > 0) base = base * base;
  }
  return result;
}

inline double ipow(double a, int n) {
  if (n < 0) return 1.0 / ipow(a, -n);
  double result = 1.0, base = a;
  while (n > 0) {
    if (n & 1) result *= base;
    n >>= 1;
    if (n > 0) base *= base;
  }
  return result;
}

template <class T, int K>
Jet<T, K> pow(const Jet<T, K>& a, const Jet<T, K>& b) {
  return exp(b * log(a));
}

template <class T, int K>
Jet<T, K> atan2(const Jet<T, K>& y, const Jet<T, K>& x) {
  const double y0 = y.base(), x0 = x.base();
  // Same nilpotent part as atan(y/x) (or -atan(x/y)), shifted to the right
  // branch; pick the quotient that stays bounded.
  Jet<T, K> r = std::abs(x0) >= std::abs(y0) ? atan(y / x) : -atan(x / y);
  r[0] = T(std::atan2(y0, x0));
  return r;
}

template <class T, int K>
Jet<T, K> min(const Jet<T, K>& a, const Jet<T, K>& b) {
  return b.base() < a.base() ? b : a;
}
template <class T, int K>
Jet<T, K> max(const Jet<T, K>& a, const Jet<T, K>& b) {
  return b.base() > a.base() ? b : a;
}

// The scalar types every model evaluates: plain values, first derivatives,
// real second derivatives, complex multilinear forms up to third order, and
// up to fifth order (the coefficients of codimension-two points, such as the
// second Lyapunov coefficient, need fourth and fifth derivatives; a
// ComplexJet5 gives the mixed derivative over every subset of its five
// directions at once).
using Dual = Jet<double, 1>;
using Jet2 = Jet<double, 2>;
using ComplexJet3 = Jet<std::complex<double>, 3>;
using ComplexJet5 = Jet<std::complex<double>, 5>;

}  // namespace bifctl
