// Copyright 2026 The pomcpe Authors.

#include "server/call_alarms.h"

namespace pomcpe {

CallAlarms::~CallAlarms() {
  std::thread thread;
  {
    MutexLock lock(&mu_);
    stopping_ = true;
    thread.swap(thread_);
  }
  changed_.SignalAll();
  if (thread.joinable()) thread.join();
}

CallAlarms::Armed::Armed(CallAlarms* alarms, absl::Time when, grpc::ServerContext* context)
    : alarms_(alarms) {
  bool first;
  {
    MutexLock lock(&alarms_->mu_);
    key_ = {when, alarms_->next_id_++};
    alarms_->alarms_.emplace(key_, context);
    first = alarms_->alarms_.begin()->first == key_;
    if (!alarms_->thread_.joinable()) alarms_->thread_ = std::thread([a = alarms_] { a->Run(); });
  }
  if (first) alarms_->changed_.SignalAll();
}

CallAlarms::Armed::~Armed() {
  MutexLock lock(&alarms_->mu_);
  alarms_->alarms_.erase(key_);
}

bool CallAlarms::Armed::fired() const {
  MutexLock lock(&alarms_->mu_);
  return alarms_->alarms_.count(key_) == 0;
}

void CallAlarms::Run() {
  MutexLock lock(&mu_);
  while (!stopping_) {
    if (alarms_.empty()) {
      changed_.Wait(&mu_);
      continue;
    }
    const auto first = alarms_.begin();
    if (absl::Now() < first->first.first) {
      changed_.WaitUntil(&mu_, first->first.first);
      continue;
    }
    // TryCancel under the lock: the Armed that owns it cannot return (and
    // its call end) meanwhile, since its destructor takes the lock.
    first->second->TryCancel();
    alarms_.erase(first);
  }
}

}  // namespace pomcpe
