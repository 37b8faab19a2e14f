// Copyright 2026 The pomcpe Authors.

#include "port/provenance.h"

#include <unistd.h>

#include <thread>

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace pomcpe {

Provenance CurrentProvenance() {
  Provenance p;
  p.commit = BuildCommit();
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) == 0) p.host = host;
  p.date = absl::FormatTime("%Y-%m-%dT%H:%M:%SZ", absl::Now(), absl::UTCTimeZone());
  p.cpus = static_cast<int>(std::thread::hardware_concurrency());
  return p;
}

}  // namespace pomcpe
