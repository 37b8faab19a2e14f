// Copyright 2026 The pomcpe Authors.
//
// Admission control for searches: at most `slots` cores search at once (all
// of them by default; a search with k threads holds k slots), and a search
// that holds slots while others wait hands them over after a slice (the
// server's --search_slice, 2 ms), in arrival order. Why: with more
// searching threads than cores, the kernel's time slices go round all of
// them, so a thread waits off the core for one slice per other thread (tens
// of milliseconds once there are a few dozen), and a search whose deadline
// passes while it is off the core answers that much late. A search waiting here sleeps on a deadline instead, and a
// sleeping thread that wakes is scheduled at once; the slot it gave up kept
// the cores busy in the meantime.
//
// Thread safety: every method may be called from any thread.

#ifndef POMCPE_SERVER_CPU_SLOTS_H_
#define POMCPE_SERVER_CPU_SLOTS_H_

#include <atomic>
#include <cstdint>
#include <map>

#include "absl/base/thread_annotations.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "port/mutex.h"

namespace pomcpe {

class CpuSlots {
 public:
  // `slots` >= 1; a holder hands its slot over once it has held it for
  // `slice` and someone waits.
  explicit CpuSlots(int slots, absl::Duration slice = absl::Milliseconds(1));

  CpuSlots(const CpuSlots&) = delete;
  CpuSlots& operator=(const CpuSlots&) = delete;

  // Waits, first come first served, until `count` slots are free (count is
  // clamped to [1, slots()]), at most until `deadline`; true when they were
  // taken (the caller must Release the same count). A search with
  // search_threads = k uses k cores, so it takes k slots: admission control
  // counts cores, not calls. A caller waiting for k slots keeps its place:
  // callers behind it wait too, so a wide search is not starved by narrow
  // ones. An `urgent` caller (short work someone waits on, such as Advance)
  // goes ahead of every non-urgent waiter and ends the holders' turns at
  // their next TurnIsOver check, so it waits for no slice, nor a turn of
  // the queue.
  bool Acquire(absl::Time deadline, bool urgent = false, int count = 1);
  void Release(int count = 1);

  // True when some caller is waiting in Acquire.
  bool contended() const { return waiting() > 0; }
  // How many callers wait in Acquire.
  int waiting() const { return waiting_.load(std::memory_order_relaxed); }
  // How many urgent callers wait in Acquire.
  int urgent_waiting() const { return urgent_waiting_.load(std::memory_order_relaxed); }
  int slots() const { return slots_; }
  absl::Duration slice() const { return slice_; }

  // A slot held for the length of one search.
  class Hold {
   public:
    // Acquires `count` slots of `slots` (nullptr: no admission control)
    // waiting until `deadline` at most; without them the search runs anyway
    // (it owes its caller one simulation), it just does not hold a slot.
    Hold(CpuSlots* slots, absl::Time deadline, bool urgent = false, int count = 1);
    ~Hold();
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

    // Between simulations: when others wait and the slots have been held
    // for a slice, gives them to the first of them and queues again (until
    // the deadline). Cheap when no one waits. The same as
    // `if (TurnIsOver()) Requeue();`.
    void Yield();
    // True when the slots are held, someone waits, and this holder has had
    // them for a slice, or at once when an urgent caller is among those
    // waiting.
    bool TurnIsOver() const;
    // Gives the slots back (if held) and waits in line for them again until
    // the deadline; true when they were taken.
    bool Requeue();
    // Gives the slots back (if held) without queueing again; Requeue takes
    // them again.
    void Release();
    bool held() const { return held_; }

   private:
    CpuSlots* slots_;
    absl::Time deadline_;
    absl::Time since_;  // when the slot was taken
    int count_;
    bool held_ = false;
  };

 private:
  // Wakes the first waiter when a slot is free.
  void WakeFirst() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Whether the waiter holding `ticket` may take its `count` slots.
  bool MyTurn(uint64_t ticket, int count) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return free_ >= count && queue_.begin()->first == ticket;
  }

  const int slots_;
  const absl::Duration slice_;
  Mutex mu_;
  int free_ ABSL_GUARDED_BY(mu_);
  // Urgent tickets count up from 0, the others from 2^62: the queue's order.
  uint64_t next_urgent_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t next_ticket_ ABSL_GUARDED_BY(mu_) = uint64_t{1} << 62;
  // Waiting callers by ticket, each woken alone when it is first in line
  // and a slot is free (no herd of wakeups, one per waiter, per handover).
  std::map<uint64_t, CondVar*> queue_ ABSL_GUARDED_BY(mu_);
  std::atomic<int> waiting_{0};
  std::atomic<int> urgent_waiting_{0};
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_CPU_SLOTS_H_
