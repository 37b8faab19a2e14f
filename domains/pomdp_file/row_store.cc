// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/row_store.h"

#include <algorithm>
#include <utility>

namespace pomcpe {
namespace pomdp_file {

bool RowStore::Charge(int64_t writes) {
  if (writes_ + writes > max_writes_) return false;
  writes_ += writes;
  return true;
}

RowStore::Row& RowStore::At(int64_t row, int line, int column) {
  int32_t& slot = slot_[static_cast<size_t>(row)];
  if (slot == kNoRow) {
    slot = static_cast<int32_t>(rows_.size());
    rows_.emplace_back();
  }
  Row& r = rows_[static_cast<size_t>(slot)];
  r.line = line;
  r.column = column;
  return r;
}

bool RowStore::Set(int64_t row, int32_t col, double value, int line, int column) {
  if (!Charge(1)) return false;
  Row& r = At(row, line, column);
  if (value == 0) {
    nonzeros_ -= static_cast<int64_t>(r.entries.erase(col));
    return true;
  }
  auto [it, inserted] = r.entries.try_emplace(col, value);
  if (inserted) {
    if (nonzeros_ + 1 > max_nonzeros_) {
      r.entries.erase(it);
      nonzeros_ = max_nonzeros_ + 1;  // remembered for nonzeros_exhausted()
      return false;
    }
    ++nonzeros_;
  } else {
    it->second = value;
  }
  return true;
}

bool RowStore::Fill(int64_t row, double value, int line, int column) {
  if (!Charge(num_cols_)) return false;
  Row& r = At(row, line, column);
  const int64_t before = static_cast<int64_t>(r.entries.size());
  if (value == 0) {
    r.entries.clear();
    nonzeros_ -= before;
    return true;
  }
  if (nonzeros_ - before + num_cols_ > max_nonzeros_) {
    nonzeros_ = max_nonzeros_ + 1;
    return false;
  }
  r.entries.clear();
  r.entries.reserve(num_cols_);
  for (int32_t c = 0; c < num_cols_; ++c) r.entries.emplace(c, value);
  nonzeros_ += num_cols_ - before;
  return true;
}

bool RowStore::Replace(int64_t row, absl::Span<const double> dense, int line,
                       int column) {
  if (!Charge(num_cols_)) return false;
  int64_t after = 0;
  for (double v : dense) after += v != 0;
  Row& r = At(row, line, column);
  const int64_t before = static_cast<int64_t>(r.entries.size());
  if (nonzeros_ - before + after > max_nonzeros_) {
    nonzeros_ = max_nonzeros_ + 1;
    return false;
  }
  r.entries.clear();
  for (int32_t c = 0; c < num_cols_; ++c) {
    if (dense[c] != 0) r.entries.emplace(c, dense[c]);
  }
  nonzeros_ += after - before;
  return true;
}

const RowStore::Row* RowStore::Find(int64_t row) const {
  const int32_t slot = slot_[static_cast<size_t>(row)];
  return slot == kNoRow ? nullptr : &rows_[static_cast<size_t>(slot)];
}

SparseRows RowStore::ToSparseRows(const std::vector<double>& total) const {
  SparseRows out;
  out.num_rows = num_rows_;
  out.num_cols = num_cols_;
  out.row_start.reserve(num_rows_ + 1);
  out.col.reserve(nonzeros_);
  out.value.reserve(nonzeros_);
  std::vector<std::pair<int32_t, double>> sorted;
  for (int64_t r = 0; r < num_rows_; ++r) {
    out.row_start.push_back(out.nonzeros());
    const Row* row = Find(r);
    if (row == nullptr) continue;
    sorted.assign(row->entries.begin(), row->entries.end());
    std::sort(sorted.begin(), sorted.end());
    for (const auto& [c, v] : sorted) {
      out.col.push_back(c);
      out.value.push_back(std::min(1.0, v / total[r]));
    }
  }
  out.row_start.push_back(out.nonzeros());
  return out;
}

}  // namespace pomdp_file
}  // namespace pomcpe
