// Copyright 2026 The pomcpe Authors.

#include "planner/entropy.h"

namespace pomcpe {

EntropyTables::EntropyTables() {
  for (int64_t k = 0; k < kSize; ++k) {
    const double x = static_cast<double>(k);
    count_term[k] = CountTermFromLibm(x);
    inverse[k] = k > 0 ? 1.0 / x : 0.0;
  }
}

const EntropyTables kEntropyTables;

}  // namespace pomcpe
