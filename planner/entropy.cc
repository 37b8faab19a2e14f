// Copyright 2026 The pomcpe Authors.

#include "planner/entropy.h"

namespace pomcpe {

EntropyTables::EntropyTables() {
  log[0] = inverse[0] = 0.0;
  for (int64_t k = 0; k < kSize; ++k) {
    xlog1p_inv[k] = XLog1pInv(static_cast<double>(k));
    if (k > 0) log[k] = std::log(static_cast<double>(k));
    if (k > 0) inverse[k] = 1.0 / static_cast<double>(k);
  }
}

const EntropyTables kEntropyTables;

}  // namespace pomcpe
