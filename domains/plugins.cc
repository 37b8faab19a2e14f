// Copyright 2026 The pomcpe Authors.

#include "domains/plugins.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <cstdlib>
#include <exception>
#include <set>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "port/mutex.h"
#include "port/quote.h"

namespace pomcpe {
namespace {

struct LoadedDomain {
  DomainInfo info;
  DomainFactory factory;
};

// The plugins' domains: written at start-up, read by every call that makes
// a model.
struct Registry {
  Mutex mu;
  std::vector<LoadedDomain> domains ABSL_GUARDED_BY(mu);
  std::set<std::string> loaded_paths ABSL_GUARDED_BY(mu);
};
Registry& TheRegistry() {
  static auto* registry = new Registry;  // never destroyed: models may outlive main
  return *registry;
}

class Collector final : public DomainRegistrar {
 public:
  void Add(PluginDomain domain) override { domains.push_back(std::move(domain)); }
  std::vector<PluginDomain> domains;
};

bool ValidName(absl::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    if (!absl::ascii_islower(c) && !absl::ascii_isdigit(c) && c != '_') return false;
  }
  return true;
}

bool Taken(Registry& registry, absl::string_view name) ABSL_EXCLUSIVE_LOCKS_REQUIRED(registry.mu) {
  for (const DomainInfo& d : BuiltinDomains()) {
    if (d.name == name) return true;
  }
  for (const LoadedDomain& d : registry.domains) {
    if (d.info.name == name) return true;
  }
  return false;
}

// A factory's answer with C++ exceptions turned into a status.
absl::StatusOr<std::unique_ptr<Model>> Call(const DomainFactory& factory,
                                            const DomainParams& params,
                                            absl::string_view domain) {
  try {
    absl::StatusOr<std::unique_ptr<Model>> model = factory(params);
    if (model.ok() && *model == nullptr) {
      return absl::InternalError(
          absl::StrCat("domain ", Quote(domain), ": its plugin's factory returned no model"));
    }
    return model;
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("domain ", Quote(domain),
                                            ": its plugin's factory threw: ", e.what()));
  } catch (...) {
    return absl::InternalError(
        absl::StrCat("domain ", Quote(domain), ": its plugin's factory threw"));
  }
}

// Checks one library's domains against the registry and each other, and
// builds each once with its defaults.
absl::Status Check(Registry& registry, const std::string& path,
                   const std::vector<PluginDomain>& domains) ABSL_EXCLUSIVE_LOCKS_REQUIRED(registry.mu) {
  if (domains.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat("domain plugin ", path, " registered no domain"));
  }
  std::set<std::string> names;
  for (const PluginDomain& d : domains) {
    if (!ValidName(d.name)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "domain plugin ", path, ": domain name ", Quote(d.name),
          " must be 1 to 64 lowercase letters, digits or '_'"));
    }
    if (Taken(registry, d.name) || !names.insert(d.name).second) {
      return absl::AlreadyExistsError(absl::StrCat("domain plugin ", path, ": domain ",
                                                   Quote(d.name), " is already taken"));
    }
    if (!d.factory) {
      return absl::InvalidArgumentError(
          absl::StrCat("domain plugin ", path, ": domain ", Quote(d.name), " has no factory"));
    }
    std::set<std::string> parameters;
    DomainParams defaults;
    for (const PluginParameter& p : d.parameters) {
      if (!ValidName(p.name) || !parameters.insert(p.name).second) {
        return absl::InvalidArgumentError(
            absl::StrCat("domain plugin ", path, ": domain ", Quote(d.name), ": parameter ",
                         Quote(p.name), " is repeated or not a name of lowercase letters, "
                         "digits or '_'"));
      }
      defaults[p.name] = p.default_value;
    }
    absl::StatusOr<std::unique_ptr<Model>> model = Call(d.factory, defaults, d.name);
    if (!model.ok()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "domain plugin ", path, ": domain ", Quote(d.name),
          " cannot be built with its default parameters: ", model.status().message()));
    }
  }
  return absl::OkStatus();
}

absl::Status LoadOne(Registry& registry, const std::string& path)
    ABSL_EXCLUSIVE_LOCKS_REQUIRED(registry.mu) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) {
    return absl::NotFoundError(absl::StrCat("domain plugin ", path, ": no such file"));
  }
  if (registry.loaded_paths.count(path) > 0) return absl::OkStatus();
  // RTLD_LOCAL: two plugins may define the same symbols without meeting.
  // Never dlclose'd: models made by it may outlive any caller.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    return absl::FailedPreconditionError(absl::StrCat(
        "domain plugin ", path, " cannot be loaded: ", why == nullptr ? "dlopen failed" : why));
  }
  auto* entry = reinterpret_cast<PomcpeDomainPluginEntry*>(
      dlsym(library, POMCPE_DOMAIN_PLUGIN_ENTRY_NAME));
  if (entry == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "domain plugin ", path, " has no entry point " POMCPE_DOMAIN_PLUGIN_ENTRY_NAME
        " (define it with POMCPE_DOMAIN_PLUGIN from pomcpe/plugin.h)"));
  }
  Collector collector;
  int abi = 0;
  try {
    abi = entry(kDomainPluginAbiVersion, &collector);
  } catch (const std::exception& e) {
    return absl::FailedPreconditionError(
        absl::StrCat("domain plugin ", path, ": registering its domains threw: ", e.what()));
  } catch (...) {
    return absl::FailedPreconditionError(
        absl::StrCat("domain plugin ", path, ": registering its domains threw"));
  }
  if (abi != kDomainPluginAbiVersion) {
    return absl::FailedPreconditionError(absl::StrCat(
        "domain plugin ", path, " was built for plugin ABI version ", abi,
        "; this program has version ", kDomainPluginAbiVersion,
        ": rebuild it against this pomcpe's SDK"));
  }
  if (absl::Status s = Check(registry, path, collector.domains); !s.ok()) return s;
  for (PluginDomain& d : collector.domains) {
    LoadedDomain loaded;
    loaded.info.name = d.name;
    loaded.info.description = d.description;
    loaded.info.plugin = path;
    for (const PluginParameter& p : d.parameters) {
      loaded.info.parameters.push_back({p.name, p.default_value, p.description});
    }
    loaded.factory = std::move(d.factory);
    registry.domains.push_back(std::move(loaded));
  }
  registry.loaded_paths.insert(path);
  return absl::OkStatus();
}

}  // namespace

absl::Status LoadDomainPlugins(absl::string_view paths) {
  Registry& registry = TheRegistry();
  MutexLock lock(&registry.mu);
  for (absl::string_view path : absl::StrSplit(paths, ',', absl::SkipWhitespace())) {
    if (absl::Status s = LoadOne(registry, std::string(absl::StripAsciiWhitespace(path)));
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

absl::Status LoadDomainPluginsFromFlag(absl::string_view flag) {
  if (!flag.empty()) return LoadDomainPlugins(flag);
  const char* env = std::getenv("POMCPE_DOMAIN_PLUGINS");
  return env == nullptr ? absl::OkStatus() : LoadDomainPlugins(env);
}

std::vector<DomainInfo> PluginDomains() {
  Registry& registry = TheRegistry();
  MutexLock lock(&registry.mu);
  std::vector<DomainInfo> out;
  for (const LoadedDomain& d : registry.domains) out.push_back(d.info);
  return out;
}

absl::StatusOr<std::unique_ptr<Model>> MakePluginModel(absl::string_view name,
                                                       const DomainParams& params) {
  DomainFactory factory;
  {
    Registry& registry = TheRegistry();
    MutexLock lock(&registry.mu);
    for (const LoadedDomain& d : registry.domains) {
      if (d.info.name == name) factory = d.factory;
    }
  }
  if (!factory) return absl::NotFoundError(absl::StrCat("no plugin domain ", Quote(name)));
  return Call(factory, params, name);
}

}  // namespace pomcpe
