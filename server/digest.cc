// Copyright 2026 The pomcpe Authors.

#include "server/digest.h"

#include <openssl/evp.h>

#include <cstdlib>

namespace pomcpe {

std::string Sha256(absl::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  // Fails only when OpenSSL cannot allocate; nothing sensible goes on then.
  if (EVP_Digest(data.data(), data.size(), digest, &size, EVP_sha256(), nullptr) != 1) {
    std::abort();
  }
  return std::string(reinterpret_cast<const char*>(digest), size);
}

}  // namespace pomcpe
