// Copyright 2026 The pomcpe Authors.
//
// What a binary's --help lists. Abseil lists only the flags defined in a
// source file named like the binary (server_main.cc is not
// "pomcpe-server"), so `pomcpe-server --help` said "No flags matched". Here
// --help and --helpshort list every flag defined outside Abseil itself,
// that is the project's own; --helpfull still lists all.

#ifndef POMCPE_PORT_USAGE_H_
#define POMCPE_PORT_USAGE_H_

#include <string>

#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/string_view.h"

namespace pomcpe {

// Call before absl::ParseCommandLine, instead of absl::SetProgramUsageMessage.
inline void SetUsage(absl::string_view usage) {
  absl::FlagsUsageConfig config;
  auto ours = [](absl::string_view file) { return !absl::StrContains(file, "absl/"); };
  config.contains_help_flags = ours;
  config.contains_helpshort_flags = ours;
  // Files by their path in the project ("server/server_main.cc"), not on the
  // machine that built it: this header's own path says where the tree was.
  config.normalize_filename = [](absl::string_view file) -> std::string {
    constexpr absl::string_view kThisFile = __FILE__;
    constexpr absl::string_view kFromRoot = "port/usage.h";
    const absl::string_view root = kThisFile.substr(0, kThisFile.size() - kFromRoot.size());
    if (absl::EndsWith(kThisFile, kFromRoot) && absl::StartsWith(file, root)) {
      file.remove_prefix(root.size());
    }
    return std::string(file);
  };
  absl::SetFlagsUsageConfig(config);
  absl::SetProgramUsageMessage(usage);
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_USAGE_H_
