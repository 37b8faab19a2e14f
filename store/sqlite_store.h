// Copyright 2026 The pomcpe Authors.
//
// A SessionStore in one SQLite file (Debian's libsqlite3): embedded, for a
// server on one host, and for several processes on one host sharing the
// file. WAL mode with synchronous=NORMAL: a write is durable once the call
// returns against a crash, a kill or an OOM of the server (the WAL is in
// the kernel's page cache); a power failure may lose the last writes before
// a checkpoint. The file and its -wal and -shm companions are mode 0600.

#ifndef POMCPE_STORE_SQLITE_STORE_H_
#define POMCPE_STORE_SQLITE_STORE_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "store/session_store.h"

namespace pomcpe {

// Opens (creating if need be) the file at `path`; UNAVAILABLE naming it
// when it cannot be opened or is not a pomcpe store.
absl::StatusOr<std::unique_ptr<SessionStore>> OpenSqliteStore(const std::string& path,
                                                              const SessionStoreOptions& options);

}  // namespace pomcpe

#endif  // POMCPE_STORE_SQLITE_STORE_H_
