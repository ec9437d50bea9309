#include "bifctl/linalg/assignment.hpp"

#include <limits>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::vector<int> MinimumCostAssignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows());
  if (cost.cols() != n) throw InputError("the assignment cost matrix must be square");
  if (!cost.allFinite()) throw InputError("the assignment costs must be finite");
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // Potentials u (rows) and v (columns), 1-based with a virtual column 0;
  // row_of[j] is the row matched to column j (0: none yet).
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), min_slack(n + 1);
  std::vector<int> row_of(n + 1, 0), previous(n + 1, 0);
  std::vector<char> visited(n + 1);
  for (int row = 1; row <= n; ++row) {
    // Grow a shortest augmenting path from `row` to a free column.
    row_of[0] = row;
    int column = 0;
    std::fill(min_slack.begin(), min_slack.end(), kInfinity);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[column] = 1;
      const int i = row_of[column];
      double delta = kInfinity;
      int next = 0;
      for (int j = 1; j <= n; ++j) {
        if (visited[j]) continue;
        const double slack = cost(i - 1, j - 1) - u[i] - v[j];
        if (slack < min_slack[j]) {
          min_slack[j] = slack;
          previous[j] = column;
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          next = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (visited[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_slack[j] -= delta;
        }
      }
      column = next;
    } while (row_of[column] != 0);
    // Flip the matching along the path.
    do {
      const int back = previous[column];
      row_of[column] = row_of[back];
      column = back;
    } while (column != 0);
  }
  std::vector<int> row_to_column(n);
  for (int j = 1; j <= n; ++j) row_to_column[row_of[j] - 1] = j - 1;
  return row_to_column;
}

}  // namespace bifctl
