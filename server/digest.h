// Copyright 2026 The pomcpe Authors.
//
// SHA-256 (OpenSSL's, which gRPC already links): what a store keeps instead
// of a session token, and the checksum that seals stored records.

#ifndef POMCPE_SERVER_DIGEST_H_
#define POMCPE_SERVER_DIGEST_H_

#include <string>

#include "absl/strings/string_view.h"

namespace pomcpe {

// The 32 raw bytes of SHA-256(data).
std::string Sha256(absl::string_view data);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_DIGEST_H_
