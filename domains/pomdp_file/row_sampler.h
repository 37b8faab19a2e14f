// Copyright 2026 The pomcpe Authors.
//
// Draws an entry of a sparse probability row (T(a, s, .), O(a, s', .), the
// start distribution) in the planner's hot loop. Two methods, chosen per
// model and compared by bench/pomdp_sampling_bench.cc:
//  - kAlias: Walker / Vose alias tables, O(1): one 64-bit draw picks a column
//    with its high bits (Lemire's multiply) and flips the column's biased coin
//    with the low 64 bits of the same product;
//  - kCumulative: running sums, a linear scan for short rows and binary search
//    for long ones, O(log n).
// A row with one entry is returned without drawing anything, so deterministic
// models (most rows of most files) pay nothing for randomness.

#ifndef POMCPE_DOMAINS_POMDP_FILE_ROW_SAMPLER_H_
#define POMCPE_DOMAINS_POMDP_FILE_ROW_SAMPLER_H_

#include <algorithm>
#include <cstdint>
#include <vector>

#include "domains/pomdp_file/pomdp.h"
#include "pomcpe/random.h"

namespace pomcpe {

enum class RowSampling : uint8_t { kAlias, kCumulative };

class RowSampler {
 public:
  RowSampler() = default;
  // `rows` must outlive the sampler; every row must sum to 1.
  RowSampler(const SparseRows* rows, RowSampling method);

  // Index into rows->col / rows->value of an entry of row `r`, drawn with the
  // row's probabilities. The row must not be empty.
  int64_t Sample(int64_t r, Rng& rng) const {
    const int64_t begin = rows_->row_start[r];
    const int64_t n = rows_->row_start[r + 1] - begin;
    if (n == 1) return begin;
    if (method_ == RowSampling::kAlias) {
      const unsigned __int128 product =
          static_cast<unsigned __int128>(rng.Next()) * static_cast<uint64_t>(n);
      const int64_t i = begin + static_cast<int64_t>(product >> 64);
      return static_cast<uint64_t>(product) < threshold_[i] ? i : begin + alias_[i];
    }
    const double u = rng.UniformDouble();
    const double* c = cumulative_.data();
    if (n <= 8) {
      int64_t i = begin;
      while (i < begin + n - 1 && u >= c[i]) ++i;
      return i;
    }
    return std::min(begin + n - 1,
                    static_cast<int64_t>(std::upper_bound(c + begin, c + begin + n, u) - c));
  }

  RowSampling method() const { return method_; }
  // Bytes held beyond the rows themselves.
  int64_t bytes() const {
    return static_cast<int64_t>(threshold_.size() * sizeof(uint64_t) +
                                alias_.size() * sizeof(int32_t) +
                                cumulative_.size() * sizeof(double));
  }

 private:
  const SparseRows* rows_ = nullptr;
  RowSampling method_ = RowSampling::kAlias;
  std::vector<uint64_t> threshold_;  // kAlias: keep column i when low bits < this
  std::vector<int32_t> alias_;       // kAlias: offset within the row otherwise
  std::vector<double> cumulative_;   // kCumulative
};

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_ROW_SAMPLER_H_
