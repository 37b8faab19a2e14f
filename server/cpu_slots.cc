// Copyright 2026 The pomcpe Authors.

#include "server/cpu_slots.h"

#include <algorithm>

namespace pomcpe {

CpuSlots::CpuSlots(int slots, absl::Duration slice)
    : slots_(slots < 1 ? 1 : slots), slice_(slice), free_(slots_) {}

bool CpuSlots::Acquire(absl::Time deadline, bool urgent, int count) {
  count = std::clamp(count, 1, slots_);
  MutexLock lock(&mu_);
  if (free_ >= count && queue_.empty()) {
    free_ -= count;
    return true;
  }
  const uint64_t ticket = urgent ? next_urgent_++ : next_ticket_++;
  CondVar turn;
  queue_.emplace(ticket, &turn);
  waiting_.fetch_add(1, std::memory_order_relaxed);
  if (urgent) urgent_waiting_.fetch_add(1, std::memory_order_relaxed);
  bool got = MyTurn(ticket, count);
  while (!got) {
    const bool signalled = turn.WaitUntil(&mu_, deadline);
    got = MyTurn(ticket, count);
    if (!signalled) break;
  }
  queue_.erase(ticket);
  waiting_.fetch_sub(1, std::memory_order_relaxed);
  if (urgent) urgent_waiting_.fetch_sub(1, std::memory_order_relaxed);
  if (got) free_ -= count;
  WakeFirst();
  return got;
}

void CpuSlots::Release(int count) {
  MutexLock lock(&mu_);
  free_ += std::clamp(count, 1, slots_);
  WakeFirst();
}

void CpuSlots::WakeFirst() {
  // The first waiter may need more slots than are free; it checks and
  // sleeps again, and the next Release wakes it again.
  if (free_ > 0 && !queue_.empty()) queue_.begin()->second->Signal();
}

CpuSlots::Hold::Hold(CpuSlots* slots, absl::Time deadline, bool urgent, int count)
    : slots_(slots), deadline_(deadline), count_(count) {
  if (slots_ != nullptr) held_ = slots_->Acquire(deadline_, urgent, count_);
  since_ = absl::Now();
}

CpuSlots::Hold::~Hold() {
  if (held_) slots_->Release(count_);
}

bool CpuSlots::Hold::TurnIsOver() const {
  if (slots_ == nullptr || !held_ || !slots_->contended()) return false;
  // An urgent waiter (an Advance) does not wait for the slice to run out.
  return slots_->urgent_waiting() > 0 || absl::Now() - since_ >= slots_->slice();
}

bool CpuSlots::Hold::Requeue() {
  if (slots_ == nullptr) return true;
  if (held_) slots_->Release(count_);
  // Without a slot (the first wait timed out) this returns at once, the
  // deadline having passed.
  held_ = slots_->Acquire(deadline_, /*urgent=*/false, count_);
  since_ = absl::Now();
  return held_;
}

void CpuSlots::Hold::Release() {
  if (held_) slots_->Release(count_);
  held_ = false;
}

void CpuSlots::Hold::Yield() {
  if (slots_ == nullptr) return;
  if (held_ && !TurnIsOver()) return;
  Requeue();
}

}  // namespace pomcpe
