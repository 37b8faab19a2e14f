// Copyright 2026 The pomcpe Authors.

#include "server/cpu_slots.h"

namespace pomcpe {

CpuSlots::CpuSlots(int slots, absl::Duration slice)
    : slots_(slots < 1 ? 1 : slots), slice_(slice), free_(slots_) {}

bool CpuSlots::Acquire(absl::Time deadline, bool urgent) {
  std::unique_lock<std::mutex> lock(mu_);
  if (free_ > 0 && queue_.empty()) {
    --free_;
    return true;
  }
  const uint64_t ticket = urgent ? next_urgent_++ : next_ticket_++;
  std::condition_variable turn;
  queue_.emplace(ticket, &turn);
  waiting_.fetch_add(1, std::memory_order_relaxed);
  auto my_turn = [&] { return free_ > 0 && queue_.begin()->first == ticket; };
  bool got = true;
  if (deadline == absl::InfiniteFuture()) {
    turn.wait(lock, my_turn);
  } else {
    got = turn.wait_until(lock, absl::ToChronoTime(deadline), my_turn);
  }
  queue_.erase(ticket);
  waiting_.fetch_sub(1, std::memory_order_relaxed);
  if (got) --free_;
  WakeFirst();
  return got;
}

void CpuSlots::Release() {
  std::lock_guard<std::mutex> lock(mu_);
  ++free_;
  WakeFirst();
}

void CpuSlots::WakeFirst() {
  if (free_ > 0 && !queue_.empty()) queue_.begin()->second->notify_one();
}

CpuSlots::Hold::Hold(CpuSlots* slots, absl::Time deadline, bool urgent)
    : slots_(slots), deadline_(deadline) {
  if (slots_ != nullptr) held_ = slots_->Acquire(deadline_, urgent);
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
