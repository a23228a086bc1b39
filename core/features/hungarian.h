#pragma once
// Kuhn-Munkres (Hungarian) assignment, O(n^3), with potentials and the
// shortest augmenting path per row (the Jonker-Volgenant-style formulation).
// The workspace is kept between calls, so solving the small per-frame
// problems of the tracker allocates nothing once it has seen the largest size.
#include <vector>

namespace opensf {

class HungarianSolver {
 public:
  // cost: rows x cols, row-major, rows <= cols. Fills row_to_col (size rows)
  // with a column per row minimising the total cost; returns that total.
  double solve(const std::vector<double>& cost, int rows, int cols, std::vector<int>& row_to_col);

 private:
  std::vector<double> u_, v_, min_to_;
  std::vector<int> match_, way_;
  std::vector<char> used_;
};

}  // namespace opensf
