// Copyright 2026 The pomcpe Authors.

#include "server/cpu_slots.h"

namespace pomcpe {

CpuSlots::CpuSlots(int slots, absl::Duration slice)
    : slots_(slots < 1 ? 1 : slots), slice_(slice), free_(slots_) {}

bool CpuSlots::Acquire(absl::Time deadline) {
  absl::MutexLock lock(&mu_);
  if (free_ > 0 && queue_.empty()) {
    --free_;
    return true;
  }
  const uint64_t ticket = next_ticket_++;
  queue_.insert(ticket);
  waiting_.fetch_add(1, std::memory_order_relaxed);
  struct Turn {
    CpuSlots* self;
    uint64_t ticket;
    bool operator()() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(self->mu_) {
      return self->free_ > 0 && *self->queue_.begin() == ticket;
    }
  } turn{this, ticket};
  const bool got = mu_.AwaitWithDeadline(absl::Condition(&turn), deadline);
  queue_.erase(ticket);
  waiting_.fetch_sub(1, std::memory_order_relaxed);
  if (got) --free_;
  return got;
}

void CpuSlots::Release() {
  absl::MutexLock lock(&mu_);
  ++free_;
}

CpuSlots::Hold::Hold(CpuSlots* slots, absl::Time deadline)
    : slots_(slots), deadline_(deadline) {
  if (slots_ != nullptr) held_ = slots_->Acquire(deadline_);
  since_ = absl::Now();
}

CpuSlots::Hold::~Hold() {
  if (held_) slots_->Release();
}

void CpuSlots::Hold::Yield() {
  if (slots_ == nullptr) return;
  if (held_) {
    if (!slots_->contended() || absl::Now() - since_ < slots_->slice()) return;
    slots_->Release();
  }
  // Without a slot (the first wait timed out) this returns at once, the
  // deadline having passed.
  held_ = slots_->Acquire(deadline_);
  since_ = absl::Now();
}

}  // namespace pomcpe
