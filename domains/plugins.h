// Copyright 2026 The pomcpe Authors.
//
// Loads domain plugins (include/pomcpe/plugin.h) and keeps the domains they
// register beside the built-in ones, for domains/registry.h to find. The
// binaries call LoadDomainPlugins once at start-up, from --domain_plugins;
// nothing a client sends reaches it.
//
// Thread safety: every function may be called from any thread; a load is
// meant to finish before the process serves.

#ifndef POMCPE_DOMAINS_PLUGINS_H_
#define POMCPE_DOMAINS_PLUGINS_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "domains/registry.h"
#include "pomcpe/model.h"
#include "pomcpe/plugin.h"

namespace pomcpe {

// Loads every library of `paths` (comma-separated; empty: none) in order.
// The first refusal stops the load and says which library and why:
// NOT_FOUND for a missing file, FAILED_PRECONDITION for a library that
// dlopen refuses, that has no pomcpe_domain_plugin, that was built against
// another ABI version (both named), that registers nothing, or whose
// factory throws or fails on the defaults; ALREADY_EXISTS for a domain
// name taken by a built-in domain or an earlier plugin; INVALID_ARGUMENT
// for a bad domain or parameter name or a missing factory. Domains of a
// refused library are not added. A path loaded before is skipped.
absl::Status LoadDomainPlugins(absl::string_view paths);

// The libraries a --domain_plugins flag names, or $POMCPE_DOMAIN_PLUGINS
// when the flag is empty (the container's way to name them).
absl::Status LoadDomainPluginsFromFlag(absl::string_view flag);

// The flag's one-line help, the same in every binary.
inline constexpr char kDomainPluginsHelp[] =
    "comma-separated domain plugin libraries (.so, built with the SDK's "
    "pomcpe_add_domain_plugin) to load at start-up; empty: $POMCPE_DOMAIN_PLUGINS";

// The domains plugins have registered, in load order (DomainInfo::plugin
// names the library).
std::vector<DomainInfo> PluginDomains();

// NOT_FOUND when no plugin registered `name`; otherwise the plugin's
// factory applied to `params` (every declared parameter, defaults filled
// in), a throw becoming INTERNAL.
absl::StatusOr<std::unique_ptr<Model>> MakePluginModel(absl::string_view name,
                                                       const DomainParams& params);

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_PLUGINS_H_
