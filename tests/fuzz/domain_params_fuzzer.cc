// Copyright 2026 The pomcpe Authors.
//
// libFuzzer target for the domain-parameter parser ("k1=1,k2=2,start=E") and
// the registry behind it. The first byte picks a built-in domain (not
// pomdp_file: a fuzzer must not open files), the rest is the parameter text.
// Any input gives a model or INVALID_ARGUMENT / NOT_FOUND, never a crash; a
// model that is made steps within its declared ranges.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "domains/registry.h"

namespace {

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant failed: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kDomains[] = {"long_hallway", "tiger", "rocksample", "no_such_domain"};
  const std::string domain = kDomains[data[0] % 4];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  absl::StatusOr<std::map<std::string, std::string>> params = pomcpe::ParseDomainParams(text);
  if (!params.ok()) {
    Check(params.status().code() == absl::StatusCode::kInvalidArgument, "parse error code");
  }
  absl::StatusOr<std::unique_ptr<pomcpe::Model>> model = pomcpe::MakeModel(domain, text);
  if (!model.ok()) {
    const absl::StatusCode code = model.status().code();
    Check(code == absl::StatusCode::kInvalidArgument || code == absl::StatusCode::kNotFound,
          "make error code");
    Check(!model.status().message().empty(), "an error says why");
    return 0;
  }
  Check(params.ok(), "a model only from parameters that parse");
  pomcpe::Rng rng(size);
  pomcpe::State s = (*model)->SampleInitialState(rng);
  for (int i = 0; i < 32 && !(*model)->IsTerminal(s); ++i) {
    const int a = static_cast<int>(rng.Uniform((*model)->num_actions()));
    const pomcpe::StepResult r = (*model)->Step(s, a, rng);
    Check(r.observation >= 0 && r.observation < (*model)->num_observations(), "observation");
    Check(r.reward >= (*model)->min_reward() && r.reward <= (*model)->max_reward(), "reward");
    Check(r.terminal == (*model)->IsTerminal(r.next), "terminal flag");
    s = r.next;
  }
  return 0;
}
