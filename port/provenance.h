// Copyright 2026 The pomcpe Authors.
//
// Where a result came from. Every results line the project's tools print
// (pomcpe-experiment --json, pomcpe-load --json, pomcpe-bench's context)
// carries these, so a figure in docs/ can be traced to the commit and the
// machine that made it.

#ifndef POMCPE_PORT_PROVENANCE_H_
#define POMCPE_PORT_PROVENANCE_H_

#include <string>

namespace pomcpe {

// `git describe --always --dirty` of the source tree when the binary was
// built ("-dirty": uncommitted changes), or "unknown" outside a checkout.
const char* BuildCommit();

struct Provenance {
  std::string commit;  // BuildCommit()
  std::string host;    // gethostname()
  std::string date;    // now, UTC, RFC 3339 to the second
  int cpus = 0;        // std::thread::hardware_concurrency()
};

Provenance CurrentProvenance();

}  // namespace pomcpe

#endif  // POMCPE_PORT_PROVENANCE_H_
