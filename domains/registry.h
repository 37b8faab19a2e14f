// Copyright 2026 The pomcpe Authors.
//
// Looks built-in domains up by name, with parameters given as a string
// "key=value,key=value" (for example "k1=1,k2=1,start=E" or "n=7,k=8").
// Every error is an absl::Status (INVALID_ARGUMENT for a bad request,
// NOT_FOUND for an unknown domain) whose message names what was wrong and what
// is allowed, so a client can show it to a person as is.

#ifndef POMCPE_DOMAINS_REGISTRY_H_
#define POMCPE_DOMAINS_REGISTRY_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "pomcpe/model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/pomdp_file/row_sampler.h"

namespace pomcpe {

struct DomainParameter {
  std::string name;
  std::string default_value;
  std::string description;
};

struct DomainInfo {
  std::string name;
  std::string description;
  std::vector<DomainParameter> parameters;
  std::string plugin;  // the library that registered it; empty for a built-in domain
};

// Every built-in domain, in a fixed order.
const std::vector<DomainInfo>& BuiltinDomains();

// The built-in domains, then those of the plugins loaded so far
// (domains/plugins.h), in load order.
std::vector<DomainInfo> AllDomains();

// Parses "key=value,key=value". Whitespace around keys and values is ignored;
// an empty string is no parameters. Duplicate keys and entries without '='
// are errors.
absl::StatusOr<std::map<std::string, std::string>> ParseDomainParams(
    absl::string_view text);

// Creates domain `name` (built-in or a plugin's) with `params`; parameters
// not given take their defaults. NOT_FOUND for an unknown name, INVALID_ARGUMENT for an unknown
// parameter or a bad value. A pomdp_file's path is opened as given, and
// parsed within `limits`.
absl::StatusOr<std::unique_ptr<Model>> MakeModel(absl::string_view name,
                                                 absl::string_view params,
                                                 const PomdpLimits& limits = PomdpLimits());

// The pomdp_file domain from a file's text (`name` prefixes parse errors);
// `params` may set every pomdp_file parameter except path.
absl::StatusOr<std::unique_ptr<Model>> MakePomdpModelFromText(
    absl::string_view params, absl::string_view text, absl::string_view name,
    const PomdpLimits& limits = PomdpLimits());

// "alias" or "cumulative" (the pomdp_file domain's sampler parameter).
absl::StatusOr<RowSampling> ParseRowSampling(absl::string_view name);

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_REGISTRY_H_
