#include "core/features/hungarian.h"

#include <algorithm>
#include <limits>

namespace opensf {

double HungarianSolver::solve(const std::vector<double>& cost, int rows, int cols,
                              std::vector<int>& row_to_col) {
  row_to_col.assign(static_cast<std::size_t>(rows), -1);
  if (rows == 0) return 0;
  const auto n = static_cast<std::size_t>(rows), m = static_cast<std::size_t>(cols);
  // 1-based with a virtual column 0, as in the classic formulation.
  u_.assign(n + 1, 0);
  v_.assign(m + 1, 0);
  match_.assign(m + 1, 0);  // match_[j] = row (1-based) assigned to column j
  way_.assign(m + 1, 0);
  min_to_.resize(m + 1);
  used_.resize(m + 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i <= n; ++i) {
    match_[0] = static_cast<int>(i);
    std::size_t j0 = 0;
    std::fill(min_to_.begin(), min_to_.end(), inf);
    std::fill(used_.begin(), used_.end(), 0);
    do {
      used_[j0] = 1;
      const auto i0 = static_cast<std::size_t>(match_[j0]);
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double reduced = cost[(i0 - 1) * m + (j - 1)] - u_[i0] - v_[j];
        if (reduced < min_to_[j]) {
          min_to_[j] = reduced;
          way_[j] = static_cast<int>(j0);
        }
        if (min_to_[j] < delta) {
          delta = min_to_[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[static_cast<std::size_t>(match_[j])] += delta;
          v_[j] -= delta;
        } else {
          min_to_[j] -= delta;
        }
      }
      j0 = j1;
    } while (match_[j0] != 0);
    do {  // augment along the path
      const auto j1 = static_cast<std::size_t>(way_[j0]);
      match_[j0] = match_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= m; ++j)
    if (match_[j] != 0) {
      row_to_col[static_cast<std::size_t>(match_[j] - 1)] = static_cast<int>(j - 1);
      total += cost[static_cast<std::size_t>(match_[j] - 1) * m + (j - 1)];
    }
  return total;
}

}  // namespace opensf
