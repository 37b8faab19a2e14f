// Copyright 2026 The pomcpe Authors.
//
// The operator's view of the calls: one structured line per RPC on stderr
// at --v=1,
//
//   rpc method=Plan session="ID" code=0 duration_ms=12.345
//   rpc method=Plan session="ID" code=3 duration_ms=0.210 error=...
//
// and at any verbosity for every refusal at one of the server's limits (an
// operator sees what clients ask beyond them), every exception a model
// threw (port/model_fault.h: a plugin's bug), and every failure of the
// session store (named by its path or address, which the client's message
// never holds). What a client sent is quoted or escaped, so that it cannot
// forge a line.

#ifndef POMCPE_SERVER_RPC_LOG_H_
#define POMCPE_SERVER_RPC_LOG_H_

#include <chrono>
#include <cstdio>
#include <string>

#include "absl/status/status.h"

namespace pomcpe {

// RESOURCE_EXHAUSTED, or a status marked AtServerLimit (port/status_reason.h).
bool RefusedAtALimit(const absl::Status& status);

class RpcLog {
 public:
  // `session` is the call's session id ("" for none); `store_name` the
  // server's session store's name ("" for none). Lines go to `out`.
  RpcLog(int verbosity, const char* method, std::string session, std::string store_name,
         std::FILE* out = stderr);

  // Logs the call's end as the rules above say, and returns `status`.
  const absl::Status& Done(const absl::Status& status);

 private:
  int verbosity_;
  const char* method_;
  std::string session_;
  std::string store_name_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_RPC_LOG_H_
