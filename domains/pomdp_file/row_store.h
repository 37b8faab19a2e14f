// Copyright 2026 The pomcpe Authors.
//
// The T or O matrices while a file is being parsed: rows (a * |S| + s) of
// column -> probability, created when first written, where writing 0 removes
// an entry so that a blanket `T: * : * : * 0.0` costs nothing to hold. Counts
// what it holds and what it was asked to write, so the parser can refuse a
// file before it exhausts memory or time.

#ifndef POMCPE_DOMAINS_POMDP_FILE_ROW_STORE_H_
#define POMCPE_DOMAINS_POMDP_FILE_ROW_STORE_H_

#include <cstdint>
#include <deque>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/types/span.h"
#include "domains/pomdp_file/pomdp.h"

namespace pomcpe {
namespace pomdp_file {

class RowStore {
 public:
  struct Row {
    absl::flat_hash_map<int32_t, double> entries;
    int line = 0;  // where the row was last written, for error messages
    int column = 0;
  };

  // `num_rows` is within the parser's max_rows: a slot index per row is
  // allocated up front (4 bytes each), the rows themselves when written.
  RowStore(int64_t num_rows, int32_t num_cols, int64_t max_nonzeros,
           int64_t max_writes)
      : num_rows_(num_rows),
        num_cols_(num_cols),
        max_nonzeros_(max_nonzeros),
        max_writes_(max_writes),
        slot_(static_cast<size_t>(num_rows), kNoRow) {}

  // Each returns false, changing nothing, when the write would pass a limit;
  // exhausted() then says which.
  bool Set(int64_t row, int32_t col, double value, int line, int column);
  // Every column of `row` set to `value` (uniform rows, `*` next states).
  bool Fill(int64_t row, double value, int line, int column);
  // The whole row replaced by `dense` (num_cols values).
  bool Replace(int64_t row, absl::Span<const double> dense, int line, int column);

  const Row* Find(int64_t row) const;
  int64_t nonzeros() const { return nonzeros_; }
  int32_t num_cols() const { return num_cols_; }
  bool nonzeros_exhausted() const { return nonzeros_ > max_nonzeros_; }

  // Compressed rows, columns sorted, each row divided by `total[row]` (its
  // sum, so that it sums to 1; a division keeps a lone entry exactly 1).
  SparseRows ToSparseRows(const std::vector<double>& total) const;

 private:
  bool Charge(int64_t writes);
  Row& At(int64_t row, int line, int column);

  int64_t num_rows_;
  int32_t num_cols_;
  int64_t max_nonzeros_;
  int64_t max_writes_;
  int64_t nonzeros_ = 0;
  int64_t writes_ = 0;
  static constexpr int32_t kNoRow = -1;
  // Row r is rows_[slot_[r]] once written. By index rather than hashed:
  // a file may write a million rows, and a hash map of them cost seconds
  // in cache misses and ~100 bytes a row.
  std::vector<int32_t> slot_;
  std::deque<Row> rows_;
};

}  // namespace pomdp_file
}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_ROW_STORE_H_
