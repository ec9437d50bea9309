// Models with many bifurcations at places known in closed form, for the
// detection tests: written as model-file text so that the command-line
// tests can use them too.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace bifctl::testing {

// A chain of Hopf oscillators z_k' = (mu - a_k + i w_k) z_k - |z_k|^2 z_k +
// coupling z_{k-1}, k = 1..count (z_k = x_k + i y_k). The coupling runs one
// way only, so the Jacobian at the origin is block lower triangular and its
// eigenvalues are those of the blocks, mu - a_k +- i w_k: the origin has a
// Hopf point at every mu = a_k exactly, however strong the coupling (which
// makes the eigenvectors far from orthogonal). The a_k and w_k are drawn
// from `seed`: a_k in [a_low, a_high], w_k in [0.9, 1.1] (close frequencies,
// so that following the pairs takes a proper matching).
struct OscillatorChain {
  std::string text;
  std::vector<double> hopf;  // the a_k, sorted
};

inline OscillatorChain MakeOscillatorChain(int count, unsigned seed, double a_low = 0.02,
                                           double a_high = 0.3, double coupling = 0.3) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> shift(a_low, a_high), frequency(0.9, 1.1);
  OscillatorChain chain;
  std::string states, parameters, equations;
  parameters += "mu = 0.0\n";
  parameters += fmt::format("coupling = {:.17g}\n", coupling);
  for (int k = 1; k <= count; ++k) {
    const double a = shift(random), w = frequency(random);
    chain.hopf.push_back(a);
    states += fmt::format("x{} = 0.0\ny{} = 0.0\n", k, k);
    parameters += fmt::format("a{} = {:.17g}\nw{} = {:.17g}\n", k, a, k, w);
    const std::string from_x = k == 1 ? "" : fmt::format(" + coupling*x{}", k - 1);
    const std::string from_y = k == 1 ? "" : fmt::format(" + coupling*y{}", k - 1);
    equations += fmt::format(
        "x{0} = \"(mu - a{0})*x{0} - w{0}*y{0} - x{0}*(x{0}^2 + y{0}^2){1}\"\n"
        "y{0} = \"w{0}*x{0} + (mu - a{0})*y{0} - y{0}*(x{0}^2 + y{0}^2){2}\"\n",
        k, from_x, from_y);
  }
  std::sort(chain.hopf.begin(), chain.hopf.end());
  chain.text = "[model]\nname = \"oscillator_chain\"\n[states]\n" + states + "[parameters]\n" +
               parameters + "[equations]\n" + equations;
  return chain;
}

// A ring of `count` identical Hopf oscillators with diffusive coupling
// z_k' = (mu + i) z_k - |z_k|^2 z_k + D (z_{k+1} - 2 z_k + z_{k-1}): the
// origin's eigenvalues are mu - 2 D (1 - cos(2 pi m / count)) +- i, and the
// modes m and count - m give the same pair: repeated eigenvalues, by
// symmetry. Hopf points at mu = 2 D (1 - cos(2 pi m / count)).
inline std::string MakeOscillatorRing(int count, double diffusion) {
  std::string states, equations;
  for (int k = 0; k < count; ++k) {
    const int prev = (k + count - 1) % count, next = (k + 1) % count;
    states += fmt::format("x{} = 0.0\ny{} = 0.0\n", k, k);
    equations += fmt::format(
        "x{0} = \"mu*x{0} - y{0} - x{0}*(x{0}^2 + y{0}^2) + D*(x{1} - 2*x{0} + x{2})\"\n"
        "y{0} = \"x{0} + mu*y{0} - y{0}*(x{0}^2 + y{0}^2) + D*(y{1} - 2*y{0} + y{2})\"\n",
        k, next, prev);
  }
  return "[model]\nname = \"oscillator_ring\"\n[states]\n" + states +
         fmt::format("[parameters]\nmu = -0.05\nD = {:.17g}\n[equations]\n", diffusion) + equations;
}

// A chain of `cells` Brusselator cells with diffusion and zero-flux ends:
//   x_i' = a - (b + 1) x_i + x_i^2 y_i + Dx (x_{i-1} - 2 x_i + x_{i+1}),
//   y_i' = b x_i - x_i^2 y_i + Dy (y_{i-1} - 2 y_i + y_{i+1}),
// with x_0 = x_1, x_{N+1} = x_N (and the same for y). The homogeneous
// state x = a, y = b/a is an equilibrium for every b; mode k of the
// discrete Neumann Laplacian (eigenvalue -lambda_k, lambda_k = 4 sin^2(pi k
// / (2N))) gives the block [[b - 1 - Dx lambda, a^2], [-b, -a^2 - Dy
// lambda]]: Hopf points where its trace vanishes with a positive
// determinant, b = 1 + a^2 + (Dx + Dy) lambda_k, and branch points where its
// determinant vanishes, b = (1 + Dx lambda_k)(a^2 + Dy lambda_k) / (Dy
// lambda_k).
struct BrusselatorChain {
  std::string text;
  std::vector<std::pair<char, double>> points;  // ('H' or 'B', b), sorted by b
};

inline BrusselatorChain MakeBrusselatorChain(int cells, double a, double dx, double dy,
                                             double b_low, double b_high) {
  BrusselatorChain chain;
  std::string states, equations;
  for (int i = 1; i <= cells; ++i) {
    states += fmt::format("x{0} = {1:.17g}\ny{0} = {2:.17g}\n", i, a, b_low / a);
    const int prev = i == 1 ? 1 : i - 1, next = i == cells ? cells : i + 1;
    equations += fmt::format(
        "x{0} = \"a - (b + 1)*x{0} + x{0}^2*y{0} + Dx*(x{1} - 2*x{0} + x{2})\"\n"
        "y{0} = \"b*x{0} - x{0}^2*y{0} + Dy*(y{1} - 2*y{0} + y{2})\"\n",
        i, prev, next);
  }
  chain.text = "[model]\nname = \"brusselator_chain\"\n[states]\n" + states +
               fmt::format("[parameters]\na = {:.17g}\nb = {:.17g}\nDx = {:.17g}\nDy = {:.17g}\n",
                           a, b_low, dx, dy) +
               "[equations]\n" + equations;
  for (int k = 0; k < cells; ++k) {
    const double s = std::sin(M_PI * k / (2.0 * cells));
    const double lambda = 4 * s * s;
    const double hopf = 1 + a * a + (dx + dy) * lambda;
    const double det_at_hopf = (hopf - 1 - dx * lambda) * (-a * a - dy * lambda) + a * a * hopf;
    if (hopf > b_low && hopf < b_high && det_at_hopf > 0) chain.points.push_back({'H', hopf});
    if (k == 0) continue;
    const double branch = (1 + dx * lambda) * (a * a + dy * lambda) / (dy * lambda);
    if (branch > b_low && branch < b_high) chain.points.push_back({'B', branch});
  }
  std::sort(chain.points.begin(), chain.points.end(),
            [](const auto& p, const auto& q) { return p.second < q.second; });
  return chain;
}

}  // namespace bifctl::testing
