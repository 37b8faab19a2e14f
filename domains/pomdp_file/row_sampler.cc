// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/row_sampler.h"

#include <cmath>

namespace pomcpe {
namespace {

// p in [0, 1] as a 64-bit threshold; 1 (and anything that rounds to it) keeps
// the column always.
uint64_t Threshold(double p) {
  if (p >= 1.0) return UINT64_MAX;
  if (p <= 0.0) return 0;
  return static_cast<uint64_t>(std::ldexp(p, 64));
}

}  // namespace

RowSampler::RowSampler(const SparseRows* rows, RowSampling method)
    : rows_(rows), method_(method) {
  const int64_t nnz = rows->nonzeros();
  if (method == RowSampling::kCumulative) {
    cumulative_.resize(nnz);
    for (int64_t r = 0; r < rows->num_rows; ++r) {
      const int64_t b = rows->row_start[r], e = rows->row_start[r + 1];
      double sum = 0;
      for (int64_t k = b; k < e; ++k) cumulative_[k] = sum += rows->value[k];
      if (e > b) cumulative_[e - 1] = 1.0;  // rounding must not leave a gap at the top
    }
    return;
  }
  // Vose's method, per row: scaled probabilities n p_i, small ones paired
  // with large ones until every column holds exactly 1.
  threshold_.assign(nnz, UINT64_MAX);
  alias_.assign(nnz, 0);
  std::vector<double> scaled;
  std::vector<int32_t> small, large;
  for (int64_t r = 0; r < rows->num_rows; ++r) {
    const int64_t b = rows->row_start[r];
    const int32_t n = static_cast<int32_t>(rows->row_start[r + 1] - b);
    if (n <= 1) continue;
    scaled.resize(n);
    small.clear();
    large.clear();
    for (int32_t i = 0; i < n; ++i) {
      scaled[i] = rows->value[b + i] * n;
      (scaled[i] < 1.0 ? small : large).push_back(i);
    }
    while (!small.empty() && !large.empty()) {
      const int32_t s = small.back();
      small.pop_back();
      const int32_t l = large.back();
      threshold_[b + s] = Threshold(scaled[s]);
      alias_[b + s] = l;
      scaled[l] -= 1.0 - scaled[s];
      if (scaled[l] < 1.0) {
        large.pop_back();
        small.push_back(l);
      }
    }
    // What is left holds 1 up to rounding.
    for (int32_t i : small) threshold_[b + i] = UINT64_MAX;
    for (int32_t i : large) threshold_[b + i] = UINT64_MAX;
  }
}

}  // namespace pomcpe
