// How well a predictor ranks a planning cycle's candidates by energy (issue 17, item 3): what the
// planner needs is the order of the candidates' energies (and their differences, which δ weighs
// against the other critics), not their absolute values.
#pragma once

#include <vector>

namespace edwa {

// Spearman's rank correlation of a and b (ranks with ties averaged, then Pearson's r of the ranks).
// NaN when there are fewer than 2 values or either side is constant. Sizes must match.
double spearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b);

struct PairOrder {
  int pairs = 0;  // pairs whose measured energies differ by more than the gap
  int right = 0;  // of them, those the prediction orders the same way
  double share() const;  // right / pairs; NaN without pairs
};

// Over the pairs i < j whose measured energies differ by more than `min_gap_j` (closer ones have
// no order worth getting right): how many the predicted energies order the same way.
PairOrder pairOrderAgreement(const std::vector<double>& predicted, const std::vector<double>& measured, double min_gap_j);

}  // namespace edwa
