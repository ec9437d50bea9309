// The linear assignment problem: a one-to-one matching of rows to columns of
// minimal total cost (Hungarian method with shortest augmenting paths,
// O(n^3)). Used to follow eigenvalues from one point of a branch to the next:
// matching each one greedily to its nearest neighbour goes wrong when many
// move at once.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace bifctl {

// row_to_column[i] is the column matched to row i. `cost` must be square and
// finite (InputError otherwise).
std::vector<int> MinimumCostAssignment(const Eigen::MatrixXd& cost);

}  // namespace bifctl
