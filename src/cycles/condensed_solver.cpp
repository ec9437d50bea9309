#include "bifctl/cycles/condensed_solver.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "bifctl/limits/memory.hpp"
#include "bifctl/linalg/all_finite.hpp"
#include "bifctl/linalg/fixed_dimension.hpp"
#include "bifctl/linalg/small_buffer.hpp"

namespace bifctl {

CondensedSolver::CondensedSolver(int dimension, int ntst, int ncol, int extra)
    : n_(dimension), ntst_(ntst), ncol_(ncol), e_(extra) {
  rows_ = ncol_ * n_;
  cols_ = (ncol_ + 1) * n_ + e_;
  interior_ = (ncol_ - 1) * n_;
  stride_ = (cols_ + kChunk - 1) / kChunk * kChunk;
  blocks_.assign(static_cast<size_t>(ntst_) * rows_ * stride_, 0.0);
  lower_stride_ = (rows_ + kChunk - 1) / kChunk * kChunk;
  lower_.assign(static_cast<size_t>(ntst_) * interior_ * lower_stride_, 0.0);
  pivots_.assign(static_cast<size_t>(ntst_) * interior_, 0);
  inverse_pivots_.assign(static_cast<size_t>(ntst_) * interior_, 0.0);
  stage2_cols_ = 3 * n_ + e_;
  const int steps = std::max(ntst_ - 1, 0);
  stage2_.assign(static_cast<size_t>(steps) * 2 * n_ * stage2_cols_, 0.0);
  stage2_head_.assign(static_cast<size_t>(steps) * n_, 0.0);
  stage2_tau_.assign(static_cast<size_t>(steps) * n_, 0.0);
  stage2_inverse_.assign(static_cast<size_t>(steps) * n_, 0.0);
  border_interval_.assign(static_cast<size_t>(ntst_) * e_ * interior_, 0.0);
  border_mesh_.assign(static_cast<size_t>(ntst_) * e_ * n_, 0.0);
  beta_.assign(static_cast<size_t>(ntst_ + 1) * n_, 0.0);
  border_start_.assign(static_cast<size_t>(e_) * n_, 0.0);
  border_end_.assign(static_cast<size_t>(e_) * n_, 0.0);
  border_fill_.assign(static_cast<size_t>(e_) * e_, 0.0);
  row_ready_.assign(e_, 0);
}

double CondensedSolver::StorageBytes(int dimension, int ntst, int ncol, int extra) {
  const double n = dimension, N = ntst, e = extra;
  const double rows = ncol * n, cols = (ncol + 1) * n + e, interior = (ncol - 1) * n;
  const double stride = std::ceil(cols / kChunk) * kChunk;
  const double lower_stride = std::ceil(rows / kChunk) * kChunk;
  const double steps = std::max(N - 1, 0.0);
  // Elements of every array, doubles and ints (pivots) apart.
  const double doubles = N * rows * stride + N * interior * lower_stride + N * interior +
                         steps * 2 * n * (3 * n + e) + 3 * steps * n + N * e * interior +
                         N * e * n + (N + 1) * n + 3 * e * n + e * e +
                         rows * N +             // rhs_work_: one right-hand side per interval
                         n * std::max(N, 1.0);  // t_work_
  const double ints = N * interior;
  // Each array is one heap block (about 20 of them); the final n x n and
  // (2n + e)-square matrices are small.
  return 8 * doubles + 4 * ints + e + 20 * HeapBlockBytes(0) +
         8 * (3 * n * n + n * e + (2 * n + e) * (2 * n + e + 1));
}

double CondensedSolver::allocated_bytes() const {
  auto bytes = [](const auto& v) {
    return static_cast<double>(v.capacity() *
                               sizeof(typename std::decay_t<decltype(v)>::value_type));
  };
  const double vectors = bytes(blocks_) + bytes(lower_) + bytes(pivots_) + bytes(inverse_pivots_) +
                         bytes(stage2_) + bytes(stage2_head_) + bytes(stage2_tau_) +
                         bytes(stage2_inverse_) + bytes(border_interval_) + bytes(border_mesh_) +
                         bytes(beta_) + bytes(border_start_) + bytes(border_end_) +
                         bytes(border_fill_) + bytes(row_ready_);
  const double matrices =
      8.0 * (rhs_work_.size() + t_work_.size() + e_final_.size() + f_final_.size() +
             g_final_.size() + boundary_start_.size() + boundary_extra_.size() +
             final_lu_.matrixLU().size() + final_lu_.permutationP().size());
  return vectors + matrices;
}

CondensedSolver::BlockMap CondensedSolver::Block(int j) {
  factored_ = bordered_ = false;
  std::fill(row_ready_.begin(), row_ready_.end(), 0);
  return BlockMap(&blocks_[static_cast<size_t>(j) * rows_ * stride_], rows_, cols_,
                  Eigen::OuterStride<>(stride_));
}

namespace {

// acc -+ a b, fused into one rounding where the processor has fused
// multiply-adds (native builds), two roundings otherwise.
inline double MulSub(double acc, double a, double b) {
#if defined(__FMA__)
  return std::fma(-a, b, acc);
#else
  return acc - a * b;
#endif
}
inline double MulAdd(double acc, double a, double b) {
#if defined(__FMA__)
  return std::fma(a, b, acc);
#else
  return acc + a * b;
#endif
}

// row[q] -= l * pivot[q] on whole chunks, from the one holding `from` to
// `to` (a multiple of kChunk), so that the loop has no remainder and
// vectorizes to full registers.
template <int kChunk>
inline void ChunkAxpy(double* __restrict row, const double* __restrict pivot, double l, int from,
                      int to) {
  for (int q = from / kChunk * kChunk; q < to; q += kChunk)
    for (int v = 0; v < kChunk; ++v) row[q + v] = MulSub(row[q + v], l, pivot[q + v]);
}

// ChunkAxpy on two rows with one pass over the pivot row.
template <int kChunk>
inline void ChunkAxpy2(double* __restrict row0, double* __restrict row1,
                       const double* __restrict pivot, double l0, double l1, int from, int to) {
  for (int q = from / kChunk * kChunk; q < to; q += kChunk) {
    for (int v = 0; v < kChunk; ++v) {
      const double p = pivot[q + v];
      row0[q + v] = MulSub(row0[q + v], l0, p);
      row1[q + v] = MulSub(row1[q + v], l1, p);
    }
  }
}

// sum_q a[q] b[q] over whole chunks from the one holding `from` to `to` (a
// multiple of kChunk), in kChunk partial sums that vectorize; the caller
// makes the entries of b outside the wanted range zero.
template <int kChunk>
inline double ChunkDot(const double* __restrict a, const double* __restrict b, int from, int to) {
  double partial[kChunk] = {};
  for (int q = from / kChunk * kChunk; q < to; q += kChunk)
    for (int v = 0; v < kChunk; ++v) partial[v] = MulAdd(partial[v], a[q + v], b[q + v]);
  double sum = 0.0;
  for (int v = 0; v < kChunk; ++v) sum += partial[v];
  return sum;
}

}  // namespace

bool CondensedSolver::Factor() {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    factored_ = bordered_ = false;
    std::fill(row_ready_.begin(), row_ready_.end(), 0);
    const int stride = stride_, ni = interior_;
    // Stage 1: LU with partial pivoting on the interior columns (the first ni)
    // of each block; whole rows are swapped, as LAPACK getrf does. Row updates
    // run over whole chunks from the chunk holding column k + 1, so they also
    // overwrite a few eliminated positions; the multipliers are therefore
    // kept apart, by columns (lower_, swapped with their rows), which is
    // also the order the forward substitution takes them in.
    for (int j = 0; j < ntst_; ++j) {
      double* B = &blocks_[static_cast<size_t>(j) * rows_ * stride];
      double* L = &lower_[static_cast<size_t>(j) * ni * lower_stride_];  // L[k * ls + r]
      const int ls = lower_stride_;
      int* piv = &pivots_[static_cast<size_t>(j) * ni];
      double* inv = &inverse_pivots_[static_cast<size_t>(j) * ni];
      for (int k = 0; k < ni; ++k) {
        int p = k;
        double best = std::abs(B[k * stride + k]);
        for (int r = k + 1; r < rows_; ++r) {
          const double v = std::abs(B[r * stride + k]);
          if (v > best) {
            best = v;
            p = r;
          }
        }
        if (!(best > 0.0)) return false;
        piv[k] = p;
        if (p != k) {
          std::swap_ranges(B + k * stride, B + (k + 1) * stride, B + p * stride);
          for (int c = 0; c < k; ++c) std::swap(L[c * ls + k], L[c * ls + p]);
        }
        const double* pivot_row = B + k * stride;
        const double inverse = 1.0 / pivot_row[k];
        inv[k] = inverse;
        double* multipliers = L + k * ls;
        // Two rows per pass over the pivot row (a zero multiplier changes
        // nothing: x - 0 y = x).
        int r = k + 1;
        for (; r + 1 < rows_; r += 2) {
          double* row = B + r * stride;
          const double l0 = row[k] * inverse, l1 = row[stride + k] * inverse;
          multipliers[r] = l0;
          multipliers[r + 1] = l1;
          ChunkAxpy2<kChunk>(row, row + stride, pivot_row, l0, l1, k + 1, stride);
        }
        if (r < rows_) {
          double* row = B + r * stride;
          const double l = row[k] * inverse;
          multipliers[r] = l;
          ChunkAxpy<kChunk>(row, pivot_row, l, k + 1, stride);
        }
      }
    }
    // Stage 2: eliminate x_1 .. x_{N-1} by Householder QR of [F; A_k]. The
    // running relation E x_0 + F x_k + G p = g lives in the top rows of the
    // next workspace.
    const int wc = stage2_cols_;
    // s_q of each reflector (below), reused.
    SmallBuffer<64> sums_buffer(wc);
    double* sums = sums_buffer.data();
    auto condensed = [&](int j, int r) {
      return &blocks_[static_cast<size_t>(j) * rows_ * stride +
                      static_cast<size_t>(ni + r) * stride];
    };
    // Running E, F, G (row-major n x (2n + e): E | F | G).
    std::vector<double> running(static_cast<size_t>(n) * (2 * n + e_));
    const int rc = 2 * n + e_;
    for (int r = 0; r < n; ++r) {
      const double* c = condensed(0, r);
      for (int q = 0; q < n; ++q) {
        running[r * rc + q] = c[ni + q];
        running[r * rc + n + q] = c[ni + n + q];
      }
      for (int q = 0; q < e_; ++q) running[r * rc + 2 * n + q] = c[ni + 2 * n + q];
    }
    for (int k = 1; k < ntst_; ++k) {
      double* W = &stage2_[static_cast<size_t>(k - 1) * 2 * n * wc];
      double* head = &stage2_head_[static_cast<size_t>(k - 1) * n];
      double* tau = &stage2_tau_[static_cast<size_t>(k - 1) * n];
      // Columns: x_k (n) | x_0 (n) | x_{k+1} (n) | extra (e).
      for (int r = 0; r < n; ++r) {
        double* top = W + r * wc;
        double* bottom = W + (n + r) * wc;
        const double* run = &running[r * rc];
        const double* c = condensed(k, r);
        for (int q = 0; q < n; ++q) {
          top[q] = run[n + q];  // F
          top[n + q] = run[q];  // E
          top[2 * n + q] = 0.0;
          bottom[q] = c[ni + q];  // A_k
          bottom[n + q] = 0.0;
          bottom[2 * n + q] = c[ni + n + q];  // B_k
        }
        for (int q = 0; q < e_; ++q) {
          top[3 * n + q] = run[2 * n + q];        // G
          bottom[3 * n + q] = c[ni + 2 * n + q];  // P_k
        }
      }
      for (int c = 0; c < n; ++c) {
        double norm2 = 0.0;
        for (int r = c; r < 2 * n; ++r) norm2 += W[r * wc + c] * W[r * wc + c];
        const double norm = std::sqrt(norm2);
        if (!(norm > 0.0)) return false;
        const double x0 = W[c * wc + c];
        const double alpha = x0 > 0 ? -norm : norm;
        head[c] = x0 - alpha;
        tau[c] = 1.0 / (alpha * (alpha - x0));
        // s_q = tau (head W[c][q] + sum_r W[r][c] W[r][q]) for all q > c.
        for (int q = c + 1; q < wc; ++q) sums[q] = head[c] * W[c * wc + q];
        for (int r = c + 1; r < 2 * n; ++r) {
          const double v = W[r * wc + c];
          if (v == 0.0) continue;
          const double* row = W + r * wc;
          for (int q = c + 1; q < wc; ++q) sums[q] += v * row[q];
        }
        for (int q = c + 1; q < wc; ++q) sums[q] *= tau[c];
        for (int q = c + 1; q < wc; ++q) W[c * wc + q] -= sums[q] * head[c];
        for (int r = c + 1; r < 2 * n; ++r) {
          const double v = W[r * wc + c];
          if (v == 0.0) continue;
          double* row = W + r * wc;
          for (int q = c + 1; q < wc; ++q) row[q] -= sums[q] * v;
        }
        W[c * wc + c] = alpha;
        stage2_inverse_[static_cast<size_t>(k - 1) * n + c] = 1.0 / alpha;
      }
      for (int r = 0; r < n; ++r) {
        const double* bottom = W + (n + r) * wc;
        double* run = &running[r * rc];
        for (int q = 0; q < n; ++q) {
          run[q] = bottom[n + q];
          run[n + q] = bottom[2 * n + q];
        }
        for (int q = 0; q < e_; ++q) run[2 * n + q] = bottom[3 * n + q];
      }
    }
    e_final_.resize(n, n);
    f_final_.resize(n, n);
    g_final_.resize(n, e_);
    for (int r = 0; r < n; ++r) {
      for (int q = 0; q < n; ++q) {
        e_final_(r, q) = running[r * rc + q];
        f_final_(r, q) = running[r * rc + n + q];
      }
      for (int q = 0; q < e_; ++q) g_final_(r, q) = running[r * rc + 2 * n + q];
    }
    factored_ = AllFinite(e_final_) && AllFinite(f_final_) && AllFinite(g_final_);
    return factored_;
  });
}

bool CondensedSolver::SetBorders(const std::vector<Eigen::MatrixXd>& border_nodes,
                                 const Eigen::MatrixXd& border_extra) {
  for (int b = 0; b < e_; ++b) SetBorderRow(b, border_nodes[b]);
  return FinishBorders(border_extra);
}

void CondensedSolver::SetBorderRow(int b, const Eigen::MatrixXd& coefficients) {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    bordered_ = false;
    row_ready_[b] = 0;
    if (!factored_) return;
    const int stride = stride_, m = ncol_, ni = interior_, e = e_;
    // beta_ (row k at k n): the row's coefficients of mesh point k.
    double* beta = beta_.data();
    for (int k = 0; k <= ntst_; ++k)
      for (int q = 0; q < n; ++q) beta[k * n + q] = coefficients(q, k * m);
    double* fill = &border_fill_[static_cast<size_t>(b) * e];
    std::fill(fill, fill + e, 0.0);
    // Stage 1: eliminate the interior-node coefficients with the U rows.
    SmallBuffer<256> row_buffer(stride);
    double* row = row_buffer.data();
    for (int j = 0; j < ntst_; ++j) {
      const double* B = &blocks_[static_cast<size_t>(j) * rows_ * stride];
      const double* inv = &inverse_pivots_[static_cast<size_t>(j) * ni];
      double* W = &border_interval_[static_cast<size_t>(j) * e * ni + static_cast<size_t>(b) * ni];
      const double* source = coefficients.data() + static_cast<size_t>(j * m + 1) * n;
      std::copy(source, source + ni, row);
      std::fill(row + ni, row + stride, 0.0);
      for (int k = 0; k < ni; ++k) {
        // Entries before k + 1 are spent; chunks may overwrite them.
        const double w = row[k] * inv[k];
        W[k] = w;
        if (w != 0.0) ChunkAxpy<kChunk>(row, B + k * stride, w, k + 1, stride);
      }
      for (int q = 0; q < n; ++q) {
        beta[j * n + q] += row[ni + q];
        beta[(j + 1) * n + q] += row[ni + n + q];
      }
      for (int q = 0; q < e; ++q) fill[q] += row[ni + 2 * n + q];
    }
    // Stage 2: eliminate the mesh-point coefficients with the R rows.
    const int wc = stage2_cols_;
    double* b0 = beta;
    for (int k = 1; k < ntst_; ++k) {
      const double* W = &stage2_[static_cast<size_t>(k - 1) * 2 * n * wc];
      const double* inv = &stage2_inverse_[static_cast<size_t>(k - 1) * n];
      double* v = &border_mesh_[static_cast<size_t>(k) * e * n + static_cast<size_t>(b) * n];
      // V R = beta_k (R upper triangular): forward substitution.
      const double* bk = beta + k * n;
      for (int q = 0; q < n; ++q) {
        double s = bk[q];
        for (int r = 0; r < q; ++r) s -= v[r] * W[r * wc + q];
        v[q] = s * inv[q];
      }
      double* bnext = beta + (k + 1) * n;
      for (int r = 0; r < n; ++r) {
        const double vr = v[r];
        if (vr == 0.0) continue;
        const double* top = W + r * wc;
        for (int q = 0; q < n; ++q) {
          b0[q] -= vr * top[n + q];
          bnext[q] -= vr * top[2 * n + q];
        }
        for (int q = 0; q < e; ++q) fill[q] -= vr * top[3 * n + q];
      }
    }
    std::copy(beta, beta + n, &border_start_[static_cast<size_t>(b) * n]);
    std::copy(beta + ntst_ * n, beta + (ntst_ + 1) * n, &border_end_[static_cast<size_t>(b) * n]);
    row_ready_[b] = 1;
  });
}

void CondensedSolver::SetBoundary(const Eigen::MatrixXd& start, const Eigen::MatrixXd& extra) {
  boundary_start_ = start;
  boundary_extra_ = extra;
}

bool CondensedSolver::FinishBorders(const Eigen::MatrixXd& border_extra) {
  bordered_ = false;
  if (!factored_) return false;
  for (int b = 0; b < e_; ++b)
    if (!row_ready_[b]) return false;
  const int n = n_, e = e_;
  const int size = 2 * n + e;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size, size);
  K.block(0, 0, n, n) = e_final_;
  K.block(0, n, n, n) = f_final_;
  K.block(0, 2 * n, n, e) = g_final_;
  if (boundary_start_.size() == 0) {
    K.block(n, 0, n, n) = -Eigen::MatrixXd::Identity(n, n);
  } else {
    K.block(n, 0, n, n) = boundary_start_;
  }
  K.block(n, n, n, n) = Eigen::MatrixXd::Identity(n, n);
  if (boundary_extra_.size() != 0) K.block(n, 2 * n, n, e) = boundary_extra_;
  for (int b = 0; b < e; ++b) {
    for (int q = 0; q < n; ++q) {
      K(2 * n + b, q) = border_start_[b * n + q];
      K(2 * n + b, n + q) = border_end_[b * n + q];
    }
    for (int q = 0; q < e; ++q)
      K(2 * n + b, 2 * n + q) = border_extra(b, q) + border_fill_[b * e + q];
  }
  final_lu_.compute(K);
  const double rcond = final_lu_.rcond();
  bordered_ = std::isfinite(rcond) && rcond > 1e-15;
  return bordered_;
}

void CondensedSolver::ForwardInterval(int j, double* rhs) const {
  // After the row interchanges, L y = rhs by columns of L (unit lower
  // triangular, its columns zero down to the diagonal and padded with
  // zeros): y_k is final once the columns before it are applied, and its
  // column updates the rows after it, independently of each other, in whole
  // chunks of a zero-padded copy (an update from the chunk holding row k
  // subtracts zeros above it). The same operations in the same order as
  // by rows, so the same rounding.
  const int ls = lower_stride_, ni = interior_;
  const double* L = &lower_[static_cast<size_t>(j) * ni * ls];
  const int* piv = &pivots_[static_cast<size_t>(j) * ni];
  SmallBuffer<256> buffer(ls);
  double* y = buffer.data();
  std::copy(rhs, rhs + rows_, y);
  for (int k = 0; k < ni; ++k)
    if (piv[k] != k) std::swap(y[k], y[piv[k]]);
  for (int k = 0; k < ni; ++k) {
    const double yk = y[k];
    const double* column = L + k * ls;
    for (int q = k / kChunk * kChunk; q < ls; q += kChunk)
      for (int v = 0; v < kChunk; ++v) y[q + v] -= column[q + v] * yk;
  }
  std::copy(y, y + rows_, rhs);
}

void CondensedSolver::BackInterval(int j, const double* rhs, const double* x_left,
                                   const double* x_right, const double* extra,
                                   double* interior) const {
  const double* B = &blocks_[static_cast<size_t>(j) * rows_ * stride_];
  const double* inv = &inverse_pivots_[static_cast<size_t>(j) * interior_];
  const int n = n_, ni = interior_;
  // First the known part, rhs_k - sum over the columns of x_left, x_right
  // and the extras, for every row at once (independent dot products over
  // whole chunks: the unknowns, zero-padded, in the block's column order,
  // the interior ones zero); then the triangular solve, also by chunk dot
  // products (partial sums, not one chain of dependent subtractions) with
  // the interior unknowns found so far, zero where not yet found, so that
  // the spent entries left of U's diagonal in a chunk count nothing.
  const int chunked = (ni + kChunk - 1) / kChunk * kChunk;  // <= stride_
  SmallBuffer<3 * 256> buffer(stride_ + ni + chunked);
  double* w = buffer.data();
  double* c = w + stride_;
  double* x = c + ni;
  std::copy(x_left, x_left + n, w + ni);
  std::copy(x_right, x_right + n, w + ni + n);
  std::copy(extra, extra + e_, w + ni + 2 * n);
  for (int k = 0; k < ni; ++k) c[k] = rhs[k] - ChunkDot<kChunk>(B + k * stride_, w, ni, stride_);
  for (int k = ni - 1; k >= 0; --k)
    x[k] = (c[k] - ChunkDot<kChunk>(B + k * stride_, x, k + 1, chunked)) * inv[k];
  std::copy(x, x + ni, interior);
}

void CondensedSolver::BackMeshPoint(int k, const double* t, const double* x0, const double* x_next,
                                    const double* extra, double* xk) const {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    const int wc = stage2_cols_;
    const double* W = &stage2_[static_cast<size_t>(k - 1) * 2 * n * wc];
    const double* inv = &stage2_inverse_[static_cast<size_t>(k - 1) * n];
    for (int r = 0; r < n; ++r) {
      const double* top = W + r * wc;
      double s = t[r];
      for (int q = 0; q < n; ++q) s -= top[n + q] * x0[q] + top[2 * n + q] * x_next[q];
      for (int q = 0; q < e_; ++q) s -= top[3 * n + q] * extra[q];
      xk[r] = s;
    }
    for (int r = n - 1; r >= 0; --r) {
      const double* top = W + r * wc;
      double s = xk[r];
      for (int q = r + 1; q < n; ++q) s -= top[q] * xk[q];
      xk[r] = s * inv[r];
    }
  });
}

bool CondensedSolver::Solve(const Eigen::MatrixXd& rhs_collocation,
                            const Eigen::VectorXd& rhs_periodicity,
                            const Eigen::VectorXd& rhs_border, Eigen::MatrixXd* nodes,
                            Eigen::VectorXd* extra) const {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    if (!bordered_) return false;
    const int m = ncol_, wc = stage2_cols_, ni = interior_;
    Eigen::MatrixXd& rhs = rhs_work_;
    rhs = rhs_collocation;
    Eigen::VectorXd rb = rhs_border;
    for (int j = 0; j < ntst_; ++j) {
      double* r = rhs.col(j).data();
      // A zero right-hand side (the tangent's) stays zero.
      if (std::all_of(r, r + rows_, [](double v) { return v == 0.0; })) continue;
      ForwardInterval(j, r);
      const double* W = &border_interval_[static_cast<size_t>(j) * e_ * ni];
      for (int b = 0; b < e_; ++b) {
        double s = 0.0;
        for (int k = 0; k < ni; ++k) s += W[b * ni + k] * r[k];
        rb[b] -= s;
      }
    }
    // Stage 2 right-hand sides: t_k (kept) and the running g.
    Eigen::MatrixXd& t = t_work_;
    t.resize(n, std::max(ntst_, 1));
    SmallBuffer<128> y(2 * n);
    double* yk = y.data();
    std::copy(rhs.col(0).data() + ni, rhs.col(0).data() + ni + n, yk);
    for (int k = 1; k < ntst_; ++k) {
      const double* W = &stage2_[static_cast<size_t>(k - 1) * 2 * n * wc];
      const double* head = &stage2_head_[static_cast<size_t>(k - 1) * n];
      const double* tau = &stage2_tau_[static_cast<size_t>(k - 1) * n];
      std::copy(rhs.col(k).data() + ni, rhs.col(k).data() + ni + n, yk + n);
      for (int c = 0; c < n; ++c) {
        double s = head[c] * yk[c];
        for (int r = c + 1; r < 2 * n; ++r) s += W[r * wc + c] * yk[r];
        s *= tau[c];
        yk[c] -= s * head[c];
        for (int r = c + 1; r < 2 * n; ++r) yk[r] -= s * W[r * wc + c];
      }
      std::copy(yk, yk + n, t.col(k).data());
      std::copy(yk + n, yk + 2 * n, yk);
      const double* V = &border_mesh_[static_cast<size_t>(k) * e_ * n];
      for (int b = 0; b < e_; ++b)
        for (int q = 0; q < n; ++q) rb[b] -= V[b * n + q] * t(q, k);
    }
    Eigen::VectorXd final_rhs(2 * n + e_);
    final_rhs.head(n) = Eigen::Map<const Eigen::VectorXd>(yk, n);
    final_rhs.segment(n, n) = rhs_periodicity;
    final_rhs.tail(e_) = rb;
    const Eigen::VectorXd z = final_lu_.solve(final_rhs);
    nodes->resize(n, node_count());
    extra->resize(e_);
    *extra = z.tail(e_);
    nodes->col(0) = z.head(n);
    nodes->col(ntst_ * m) = z.segment(n, n);
    for (int k = ntst_ - 1; k >= 1; --k) {
      BackMeshPoint(k, t.col(k).data(), nodes->col(0).data(), nodes->col((k + 1) * m).data(),
                    extra->data(), nodes->col(k * m).data());
    }
    for (int j = 0; j < ntst_; ++j) {
      // The interior nodes are contiguous columns j m + 1 .. j m + m - 1.
      BackInterval(j, rhs.col(j).data(), nodes->col(j * m).data(), nodes->col((j + 1) * m).data(),
                   extra->data(), nodes->col(j * m + 1).data());
    }
    return AllFinite(*nodes) && AllFinite(*extra);
  });
}

Eigen::MatrixXd CondensedSolver::HomogeneousSolution(const Eigen::VectorXd& x0,
                                                     const Eigen::VectorXd& x_end) const {
  const int n = n_, m = ncol_;
  Eigen::MatrixXd nodes = Eigen::MatrixXd::Zero(n, node_count());
  const Eigen::VectorXd zero_extra = Eigen::VectorXd::Zero(e_);
  const Eigen::VectorXd zero_t = Eigen::VectorXd::Zero(n);
  nodes.col(0) = x0;
  nodes.col(ntst_ * m) = x_end;
  for (int k = ntst_ - 1; k >= 1; --k) {
    BackMeshPoint(k, zero_t.data(), nodes.col(0).data(), nodes.col((k + 1) * m).data(),
                  zero_extra.data(), nodes.col(k * m).data());
  }
  const Eigen::VectorXd zero_rhs = Eigen::VectorXd::Zero(rows_);
  for (int j = 0; j < ntst_; ++j) {
    BackInterval(j, zero_rhs.data(), nodes.col(j * m).data(), nodes.col((j + 1) * m).data(),
                 zero_extra.data(), nodes.col(j * m + 1).data());
  }
  return nodes;
}

}  // namespace bifctl
