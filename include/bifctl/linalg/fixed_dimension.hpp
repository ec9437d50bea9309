// Compile-time state dimensions for small kernels. The collocation kernels
// loop over the n components of a state vector innermost; with n a
// run-time value those loops are too short for the compiler's vectorized
// code to pay off, with n a constant they unroll into a few vector
// instructions. WithDimension(n, f) calls f.template operator()<N>() with
// N = n for the dimensions most models have, and N = 0 (use the run-time n)
// otherwise, so a kernel is written once as
//
//   WithDimension(n_, [&]<int N>() {
//     const int n = N > 0 ? N : n_;
//     ...
//   });
#pragma once

namespace bifctl {

// The largest dimension with its own instantiation.
inline constexpr int kMaxFixedDimension = 8;

template <class F>
decltype(auto) WithDimension(int n, F&& f) {
  switch (n) {
    case 1:
      return f.template operator()<1>();
    case 2:
      return f.template operator()<2>();
    case 3:
      return f.template operator()<3>();
    case 4:
      return f.template operator()<4>();
    case 5:
      return f.template operator()<5>();
    case 6:
      return f.template operator()<6>();
    case 7:
      return f.template operator()<7>();
    case 8:
      return f.template operator()<8>();
    default:
      return f.template operator()<0>();
  }
}

}  // namespace bifctl
