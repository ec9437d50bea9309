// Linear systems of periodic collocation, whose matrix is
//
//     [ J_0                  | P_0 ]   collocation, interval 0 (NCOL n rows)
//     [      J_1             | P_1 ]   ...
//     [           ...        | ... ]
//     [ -I    ...        I   |  0  ]   periodicity u(1) - u(0)
//     [ border rows          |  C  ]   e integral conditions
//
// in the node values (NTST NCOL + 1 nodes of n components, interval j owns
// nodes j NCOL .. j NCOL + NCOL) and e extra unknowns (period, parameter).
// The solver works as AUTO-07p does, in two condensation stages whose cost
// grows linearly with NTST:
//  1. in each interval, Gaussian elimination with partial pivoting removes
//     the NCOL - 1 interior nodes, leaving n equations
//     A_j x_j + B_j x_{j+1} + P_j p = r_j between consecutive mesh points;
//  2. the mesh points x_1 .. x_{NTST-1} are eliminated one after the other by
//     Householder QR of the stacked pair [F; A_k], leaving
//     E x_0 + F x_NTST + G p = g.
// The border rows are condensed alongside (they never serve as pivots), and
// a dense system of size 2n + e for (x_0, x_NTST, p) closes the solve.
// E x_0 + F x_NTST = 0 is the condensed variational equation: its pencil
// (-E, F) has the Floquet multipliers as eigenvalues (floquet.hpp).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace bifctl {

class CondensedSolver {
 public:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // A block in the solver's storage, whose rows are padded to whole chunks.
  using BlockMap = Eigen::Map<RowMatrix, 0, Eigen::OuterStride<>>;

  CondensedSolver() = default;
  CondensedSolver(int dimension, int ntst, int ncol, int extra);

  int dimension() const { return n_; }
  int ntst() const { return ntst_; }
  int ncol() const { return ncol_; }
  int extra() const { return e_; }
  int node_count() const { return ntst_ * ncol_ + 1; }

  // The memory a solver of these sizes holds once it has solved (its
  // storage and work arrays, heap overhead included): for estimates before
  // anything is allocated. allocated_bytes() is the same count for this
  // solver, from the sizes it holds.
  static double StorageBytes(int dimension, int ntst, int ncol, int extra);
  double allocated_bytes() const;

  // The block of interval j, NCOL n rows by (NCOL + 1) n + e columns, in the
  // order the elimination needs: first the interior nodes i = 1..NCOL-1
  // (columns (i - 1) n ..), then node 0 (the left end), node NCOL (the right
  // end), and the e extra unknowns; BlockColumn() gives the offsets. Fill
  // every block, then Factor().
  BlockMap Block(int j);
  // First column of local node i (0..NCOL) in a block, and of the extras.
  int BlockColumn(int node) const {
    return node == 0 ? interior_ : node == ncol_ ? interior_ + n_ : (node - 1) * n_;
  }
  int ExtraColumn() const { return interior_ + 2 * n_; }

  // Both condensation stages. False when a pivot vanishes (singular).
  bool Factor();

  // The boundary rows, start x_0 + x_NTST + extra p = r (n x n and n x e):
  // by default start = -I and extra = 0, periodicity. Antiperiodic or
  // rotated boundary conditions (the eigenfunctions of the curves of
  // period doublings and Neimark-Sacker points) set their own. Call before
  // SetBorders / FinishBorders; they stay until changed.
  void SetBoundary(const Eigen::MatrixXd& start, const Eigen::MatrixXd& extra);

  // Border rows: border_nodes[b] is n x node_count() (the coefficient of each
  // node), border_extra is e x e. Call after Factor(); false if the final
  // system is singular.
  bool SetBorders(const std::vector<Eigen::MatrixXd>& border_nodes,
                  const Eigen::MatrixXd& border_extra);
  // The same one row at a time: condense row b (n x node_count()
  // coefficients), then FinishBorders with the e x e extra coefficients. A
  // row condensed earlier for the same factorization is kept, so changing
  // one border row costs only that row.
  void SetBorderRow(int b, const Eigen::MatrixXd& coefficients);
  bool FinishBorders(const Eigen::MatrixXd& border_extra);

  // Solves with right-hand sides: collocation (NCOL n x NTST, column j for
  // interval j, rows in the order of the block rows), periodicity (n) and
  // borders (e). Returns false when the result is not finite.
  bool Solve(const Eigen::MatrixXd& rhs_collocation, const Eigen::VectorXd& rhs_periodicity,
             const Eigen::VectorXd& rhs_border, Eigen::MatrixXd* nodes,
             Eigen::VectorXd* extra) const;

  // The condensed variational equation E x_0 + F x_NTST = 0.
  const Eigen::MatrixXd& monodromy_left() const { return e_final_; }
  const Eigen::MatrixXd& monodromy_right() const { return f_final_; }

  // Node values of the solution of the homogeneous variational equation
  // (zero right-hand side, extra unknowns zero) with the given end values.
  Eigen::MatrixXd HomogeneousSolution(const Eigen::VectorXd& x0,
                                      const Eigen::VectorXd& x_end) const;

 private:
  // Stage 1 forward elimination of one interval's right-hand side (in
  // place, NCOL n values).
  void ForwardInterval(int j, double* rhs) const;
  // Stage 1 back substitution: interior nodes of interval j from its end
  // nodes and the extra unknowns (rhs as left by ForwardInterval).
  void BackInterval(int j, const double* rhs, const double* x_left, const double* x_right,
                    const double* extra, double* interior) const;
  // Stage 2: the x_k rows after elimination, x_k from the others.
  void BackMeshPoint(int k, const double* t, const double* x0, const double* x_next,
                     const double* extra, double* xk) const;

  int n_ = 0, ntst_ = 0, ncol_ = 0, e_ = 0;
  // Row updates work on chunks of this many columns (a 256-bit register).
  static constexpr int kChunk = 4;
  int rows_ = 0, cols_ = 0, stride_ = 0, interior_ = 0;
  std::vector<double> blocks_;  // ntst blocks of rows_ x stride_, row-major
  // ntst x (ni x lower_stride_): L by columns, rows_ padded to whole chunks.
  int lower_stride_ = 0;
  std::vector<double> lower_;
  std::vector<int> pivots_;             // ntst x interior_
  std::vector<double> inverse_pivots_;  // ntst x interior_: 1 / U(k, k)
  // Stage 2, step k = 1..ntst-1: a 2n x (n + 2n + e) row-major workspace
  // holding R (upper triangle), the Householder vectors below it, and the
  // transformed columns (x_0, x_{k+1}, extra).
  int stage2_cols_ = 0;
  std::vector<double> stage2_;
  std::vector<double> stage2_head_;  // first component of each reflector
  std::vector<double> stage2_tau_;
  std::vector<double> stage2_inverse_;  // 1 / R(c, c)
  Eigen::MatrixXd e_final_, f_final_, g_final_;
  // SetBoundary's matrices; empty: periodicity.
  Eigen::MatrixXd boundary_start_, boundary_extra_;
  // Border condensation.
  std::vector<double> border_interval_;  // ntst x (e x interior_)
  std::vector<double> border_mesh_;      // ntst x (e x n), V_k = beta_k R^-1
  // Condensed border rows: coefficients of x_0 and x_NTST and the fill-in
  // on the extra unknowns, row b at b * n (b * e).
  std::vector<double> border_start_, border_end_, border_fill_;
  std::vector<char> row_ready_;
  // Work arrays.
  std::vector<double> beta_;  // (ntst + 1) x n: one row's mesh coefficients
  mutable Eigen::MatrixXd rhs_work_, t_work_;
  Eigen::PartialPivLU<Eigen::MatrixXd> final_lu_;
  bool factored_ = false, bordered_ = false;
};

}  // namespace bifctl
