// Copyright 2026 The pomcpe Authors.
//
// What the example plugins' model tests share: a domain loaded from its
// plugin as a server loads it, and the Gaussian density their observation
// models are checked against.

#ifndef POMCPE_TESTS_PLUGIN_DOMAIN_H_
#define POMCPE_TESTS_PLUGIN_DOMAIN_H_

#include <cmath>
#include <memory>
#include <string>

#include "domains/plugins.h"
#include "domains/registry.h"
#include "gtest/gtest.h"
#include "pomcpe/model.h"

namespace pomcpe {

// `domain` with `params` from the plugin at `plugin` (loaded once per
// process; a second load of the same path registers nothing again), or null
// with the reason reported as a test failure.
inline std::shared_ptr<const Model> LoadPluginDomain(const char* plugin, const std::string& domain,
                                                     const std::string& params = "") {
  const absl::Status loaded = LoadDomainPlugins(plugin);
  EXPECT_TRUE(loaded.ok()) << loaded;
  absl::StatusOr<std::unique_ptr<Model>> m = MakeModel(domain, params);
  EXPECT_TRUE(m.ok()) << m.status();
  return m.ok() ? std::shared_ptr<const Model>(*std::move(m)) : nullptr;
}

// The density of Normal(mean, sd^2) at x.
inline double GaussianDensity(double x, double mean, double sd) {
  const double z = (x - mean) / sd;
  return std::exp(-0.5 * z * z) / (sd * std::sqrt(2 * M_PI));
}

}  // namespace pomcpe

#endif  // POMCPE_TESTS_PLUGIN_DOMAIN_H_
