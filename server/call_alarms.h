// Copyright 2026 The pomcpe Authors.
//
// Cancels calls that are still running at a given time. Why: a synchronous
// ServerWriter::Write blocks while the client's HTTP/2 window is full, that
// is while the client does not read, and nothing but cancelling the call
// ends it; a stream whose client stopped reading would otherwise keep its
// thread and its session for as long as the client keeps the connection.
// One thread serves every alarm, and only while some alarm is armed.
//
// Thread safety: every method may be called from any thread.

#ifndef POMCPE_SERVER_CALL_ALARMS_H_
#define POMCPE_SERVER_CALL_ALARMS_H_

#include <cstdint>
#include <map>
#include <thread>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/time/time.h"
#include "grpcpp/server_context.h"
#include "port/mutex.h"

namespace pomcpe {

class CallAlarms {
 public:
  CallAlarms() = default;
  ~CallAlarms();
  CallAlarms(const CallAlarms&) = delete;
  CallAlarms& operator=(const CallAlarms&) = delete;

  // Armed for as long as it lives: at `when` it cancels `context`'s call
  // (ServerContext::TryCancel), unless it was destroyed first. `context`
  // must outlive it.
  class Armed {
   public:
    Armed(CallAlarms* alarms, absl::Time when, grpc::ServerContext* context);
    ~Armed();
    Armed(const Armed&) = delete;
    Armed& operator=(const Armed&) = delete;
    // True when the alarm went off.
    bool fired() const;

   private:
    CallAlarms* const alarms_;
    std::pair<absl::Time, uint64_t> key_;
  };

 private:
  void Run();

  Mutex mu_;
  CondVar changed_;
  // By (when, sequence number): the first is the next to go off; one that
  // went off is no longer here.
  std::map<std::pair<absl::Time, uint64_t>, grpc::ServerContext*> alarms_ ABSL_GUARDED_BY(mu_);
  uint64_t next_id_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_ ABSL_GUARDED_BY(mu_);  // started by the first alarm
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_CALL_ALARMS_H_
