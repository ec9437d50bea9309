// First-order forward-mode automatic differentiation in N directions at once
// (vector mode): a value and its N partial derivatives. One evaluation of f
// on Gradient<N> gives f and N columns of its Jacobian, where Dual (jet.hpp)
// needs one evaluation per column; the partials of every operation are
// updated in one loop over N that the compiler vectorizes.
//
// Unused directions cost time but not accuracy, so callers round N up to
// one of a few sizes (JacobianDirections) rather than instantiating every
// model for every count.
#pragma once

#include <array>
#include <cmath>
#include <vector>

namespace bifctl {

template <int N>
class Gradient {
 public:
  static constexpr int kDirections = N;

  Gradient() : value_(0.0) { d_.fill(0.0); }
  Gradient(double value) : value_(value) {  // NOLINT: implicit, so constants mix in
    d_.fill(0.0);
  }
  // x = value + e_direction.
  static Gradient Variable(double value, int direction) {
    Gradient g(value);
    g.d_[direction] = 1.0;
    return g;
  }

  double value() const { return value_; }
  double base() const { return value_; }
  double& value() { return value_; }
  double partial(int i) const { return d_[i]; }
  double& partial(int i) { return d_[i]; }

  Gradient& operator+=(const Gradient& o) {
    value_ += o.value_;
    for (int i = 0; i < N; ++i) d_[i] += o.d_[i];
    return *this;
  }
  Gradient& operator-=(const Gradient& o) {
    value_ -= o.value_;
    for (int i = 0; i < N; ++i) d_[i] -= o.d_[i];
    return *this;
  }
  Gradient& operator*=(double s) {
    value_ *= s;
    for (int i = 0; i < N; ++i) d_[i] *= s;
    return *this;
  }
  friend Gradient operator+(Gradient a, const Gradient& b) { return a += b; }
  friend Gradient operator-(Gradient a, const Gradient& b) { return a -= b; }
  friend Gradient operator-(Gradient a) { return a *= -1.0; }
  friend Gradient operator*(Gradient a, double s) { return a *= s; }
  friend Gradient operator*(double s, Gradient a) { return a *= s; }
  friend Gradient operator*(const Gradient& a, const Gradient& b) {
    Gradient r;
    r.value_ = a.value_ * b.value_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.value_ * b.d_[i] + a.d_[i] * b.value_;
    return r;
  }
  // As Dual computes a / b, a * reciprocal(b), so that the two agree to the
  // bit (one vector-mode pass equals n one-direction passes exactly).
  friend Gradient operator/(const Gradient& a, const Gradient& b) { return a * reciprocal(b); }

  // g(a) from g(a0) and g'(a0): the chain rule.
  Gradient Chain(double g, double dg) const {
    Gradient r;
    r.value_ = g;
    for (int i = 0; i < N; ++i) r.d_[i] = dg * d_[i];
    return r;
  }

 private:
  double value_;
  std::array<double, N> d_;
};

// The derivatives below are written as jet.hpp's first Taylor coefficients
// are, operation for operation, so that results agree with Dual to the bit
// wherever the derivatives are finite (where one is infinite, as for sqrt
// at 0, Dual's value becomes NaN, inf * 0, and this one keeps the value).
template <int N>
Gradient<N> reciprocal(const Gradient<N>& a) {
  const double x = a.value();
  return a.Chain(1.0 / x, -1.0 / (x * x));
}
template <int N>
Gradient<N> exp(const Gradient<N>& a) {
  const double e = std::exp(a.value());
  return a.Chain(e, e);
}
template <int N>
Gradient<N> log(const Gradient<N>& a) {
  return a.Chain(std::log(a.value()), 1.0 / a.value());
}
template <int N>
Gradient<N> sin(const Gradient<N>& a) {
  return a.Chain(std::sin(a.value()), std::cos(a.value()));
}
template <int N>
Gradient<N> cos(const Gradient<N>& a) {
  return a.Chain(std::cos(a.value()), -std::sin(a.value()));
}
template <int N>
Gradient<N> tan(const Gradient<N>& a) {
  const double t = std::tan(a.value());
  return a.Chain(t, 1.0 + t * t);
}
template <int N>
Gradient<N> sinh(const Gradient<N>& a) {
  return a.Chain(std::sinh(a.value()), std::cosh(a.value()));
}
template <int N>
Gradient<N> cosh(const Gradient<N>& a) {
  return a.Chain(std::cosh(a.value()), std::sinh(a.value()));
}
template <int N>
Gradient<N> tanh(const Gradient<N>& a) {
  const double t = std::tanh(a.value());
  return a.Chain(t, 1.0 - t * t);
}
template <int N>
Gradient<N> sqrt(const Gradient<N>& a) {
  const double s = std::sqrt(a.value());
  return a.Chain(s, 0.5 / s);
}
template <int N>
Gradient<N> asin(const Gradient<N>& a) {
  const double x = a.value();
  return a.Chain(std::asin(x), 1.0 / std::sqrt(1.0 - x * x));
}
template <int N>
Gradient<N> acos(const Gradient<N>& a) {
  const double x = a.value();
  return a.Chain(std::acos(x), -1.0 / std::sqrt(1.0 - x * x));
}
template <int N>
Gradient<N> atan(const Gradient<N>& a) {
  const double x = a.value();
  return a.Chain(std::atan(x), 1.0 / (1.0 + x * x));
}
// |x| = sign(x) x near x != 0; at x = 0 the derivative is taken as 0, as
// for jets.
template <int N>
Gradient<N> abs(const Gradient<N>& a) {
  const double x = a.value();
  return a.Chain(std::abs(x), x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0));
}
// x^c for a real constant c.
template <int N>
Gradient<N> pow(const Gradient<N>& a, double c) {
  const double x = a.value();
  return a.Chain(std::pow(x, c), c * std::pow(x, c - 1.0));
}
template <int N>
Gradient<N> ipow(const Gradient<N>& a, int n) {
  if (n < 0) return reciprocal(ipow(a, -n));
  Gradient<N> result(1.0), base = a;
  while (n > 0) {
    if (n & 1) result = result * base;
    n >>= 1;
    if (n > 0) base = base * base;
  }
  return result;
}
template <int N>
Gradient<N> pow(const Gradient<N>& a, const Gradient<N>& b) {
  return exp(b * log(a));
}
template <int N>
Gradient<N> atan2(const Gradient<N>& y, const Gradient<N>& x) {
  const double y0 = y.value(), x0 = x.value();
  Gradient<N> r = std::abs(x0) >= std::abs(y0) ? atan(y / x) : -atan(x / y);
  r.value() = std::atan2(y0, x0);
  return r;
}
template <int N>
Gradient<N> min(const Gradient<N>& a, const Gradient<N>& b) {
  return b.value() < a.value() ? b : a;
}
template <int N>
Gradient<N> max(const Gradient<N>& a, const Gradient<N>& b) {
  return b.value() > a.value() ? b : a;
}

// The direction counts models are instantiated for: a Jacobian with
// `columns` columns uses the smallest that holds them, or none (0) when
// there are more than 16 (then one Dual pass per column).
constexpr int JacobianDirections(int columns) {
  return columns <= 4 ? 4 : columns <= 8 ? 8 : columns <= 16 ? 16 : 0;
}

// f and its Jacobian [f_x | f_p] (n rows, column-major; the f_p column only
// when parameter >= 0) from one call evaluate(x, p, u, f) on Gradient<N>.
template <int N, class Evaluate>
void GradientJacobian(int n, int np, int nu, const double* x, const double* p, const double* u,
                      int parameter, double* f, double* jacobian, const Evaluate& evaluate) {
  using G = Gradient<N>;
  // Per-thread seeds, kept between calls: x_i carries direction i, the
  // parameters and inputs none, so a call only writes the values (and
  // seeds one parameter).
  thread_local std::vector<G> xs, ps, us, fs;
  for (int i = static_cast<int>(xs.size()); i < n; ++i) xs.push_back(G::Variable(0.0, i));
  if (static_cast<int>(ps.size()) < np) ps.resize(np);
  if (static_cast<int>(us.size()) < nu) us.resize(nu);
  if (static_cast<int>(fs.size()) < n) fs.resize(n);
  for (int i = 0; i < n; ++i) xs[i].value() = x[i];
  for (int i = 0; i < np; ++i) ps[i].value() = p[i];
  for (int i = 0; i < nu; ++i) us[i].value() = u[i];
  // The parameter's seed is removed again even if the model throws.
  struct Seed {
    double* partial;
    explicit Seed(double* p) : partial(p) {
      if (partial) *partial = 1.0;
    }
    ~Seed() {
      if (partial) *partial = 0.0;
    }
  } seed(parameter >= 0 ? &ps[parameter].partial(n) : nullptr);
  evaluate(xs.data(), ps.data(), us.data(), fs.data());
  const int columns = parameter >= 0 ? n + 1 : n;
  for (int i = 0; i < n; ++i) {
    f[i] = fs[i].value();
    for (int j = 0; j < columns; ++j) jacobian[static_cast<size_t>(j) * n + i] = fs[i].partial(j);
  }
}

// GradientJacobian with the smallest instantiated N; false when the
// Jacobian has more columns than the largest.
template <class Evaluate>
bool VectorModeJacobian(int n, int np, int nu, const double* x, const double* p, const double* u,
                        int parameter, double* f, double* jacobian, const Evaluate& evaluate) {
  switch (JacobianDirections(parameter >= 0 ? n + 1 : n)) {
    case 4:
      GradientJacobian<4>(n, np, nu, x, p, u, parameter, f, jacobian, evaluate);
      return true;
    case 8:
      GradientJacobian<8>(n, np, nu, x, p, u, parameter, f, jacobian, evaluate);
      return true;
    case 16:
      GradientJacobian<16>(n, np, nu, x, p, u, parameter, f, jacobian, evaluate);
      return true;
    default:
      return false;
  }
}

}  // namespace bifctl
