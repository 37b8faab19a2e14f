// Copyright 2026 The pomcpe Authors.
//
// Domain plugins: a model written in its user's own C++, compiled into a
// shared library that pomcpe-server, pomcpe-experiment and `pomcpe run` load
// at start-up (--domain_plugins=PATH[,PATH...]). Its domains then appear in
// ListDomains and DescribeDomain and work everywhere a built-in one does.
// Only the operator's command line names a plugin: it is code, run with the
// server's rights, and no RPC can load one.
//
// A plugin defines one function that registers its domains and names it
// once with POMCPE_DOMAIN_PLUGIN:
//
//   #include "pomcpe/plugin.h"
//
//   void RegisterMine(pomcpe::DomainRegistrar& registrar) {
//     registrar.Add({
//         .name = "my_world",
//         .description = "what it is, and its source",
//         .parameters = {{"size", "7", "grid side, an integer in [2, 50]"}},
//         .factory = [](const pomcpe::DomainParams& params)
//             -> absl::StatusOr<std::unique_ptr<pomcpe::Model>> { ... },
//     });
//   }
//   POMCPE_DOMAIN_PLUGIN(RegisterMine)
//
// and builds it with the CMake package the SDK installs:
//
//   find_package(pomcpe CONFIG REQUIRED)
//   pomcpe_add_domain_plugin(my_world my_world.cc)
//
// The contract (what the loader checks at start-up, refusing the plugin
// with a message that names it and the rule):
//  - the library exports pomcpe_domain_plugin (POMCPE_DOMAIN_PLUGIN defines
//    it) and was built against this ABI version (kDomainPluginAbiVersion);
//    a plugin built against another version registers nothing and the
//    loader names both versions;
//  - every domain has a name of lowercase letters, digits and '_' that no
//    built-in domain or earlier plugin has taken, distinct parameter names,
//    and a factory;
//  - the factory, given every declared parameter (the defaults filled in
//    for those a client left out; unknown ones are refused before it is
//    called), returns a Model or an absl::Status whose message says what
//    was wrong and what is allowed (INVALID_ARGUMENT for a bad value). It
//    must not throw: the loader builds each domain once with its defaults
//    and refuses a plugin whose factory throws or fails then; a throw later
//    becomes an INTERNAL error of the call, never a crash;
//  - the Model keeps pomcpe/model.h's contract (immutable, thread-safe,
//    deterministic given the Rng).
// What a Model's function throws (a C++ exception of any type, on any of a
// search's threads) becomes an INTERNAL error of the call that met it,
// naming the domain, the exception's type and its what(); the session is
// left as it was before the call (a Plan's search tree may be dropped,
// and the message then says so), and works again once the model stops
// throwing. Not caught: abort(), a failed assert, a segfault, a stack
// overflow, a function that never returns. These end (or hang) the whole
// server process, every session with it; run a server under a supervisor
// that restarts it, with a session store to restore from, and an untrusted
// plugin in a server of its own (docs/plugins.md, "When a model fails").
// A plugin is never unloaded: its models may live as long as the process.

#ifndef POMCPE_PLUGIN_H_
#define POMCPE_PLUGIN_H_

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pomcpe/model.h"

namespace pomcpe {

// Changes whenever this header, pomcpe/model.h or pomcpe/random.h change in
// a way that a plugin compiled against the old ones would misread.
inline constexpr int kDomainPluginAbiVersion = 4;

// A domain's parameter as DescribeDomain shows it. `description` states
// its meaning and its range ("an integer in [1, 10]", "A or E").
struct PluginParameter {
  std::string name;
  std::string default_value;
  std::string description;
};

// Every declared parameter by name, defaults filled in.
using DomainParams = std::map<std::string, std::string>;

using DomainFactory =
    std::function<absl::StatusOr<std::unique_ptr<Model>>(const DomainParams& params)>;

struct PluginDomain {
  std::string name;
  std::string description;
  std::vector<PluginParameter> parameters;
  DomainFactory factory;
};

// What a plugin's registration function is given. Add() may be called any
// number of times; the loader checks each domain when the function returns.
class DomainRegistrar {
 public:
  virtual void Add(PluginDomain domain) = 0;

 protected:
  ~DomainRegistrar() = default;
};

}  // namespace pomcpe

// The plugin's one entry point. `host_abi_version` is the loader's
// kDomainPluginAbiVersion; the plugin registers its domains only when it
// equals its own, and returns its own either way.
using PomcpeDomainPluginEntry = int(int host_abi_version, pomcpe::DomainRegistrar* registrar);
#define POMCPE_DOMAIN_PLUGIN_ENTRY_NAME "pomcpe_domain_plugin"

// Defines the entry point around `register_function`, a function
// void(pomcpe::DomainRegistrar&).
#define POMCPE_DOMAIN_PLUGIN(register_function)                                       \
  extern "C" __attribute__((visibility("default"))) int pomcpe_domain_plugin(         \
      int host_abi_version, ::pomcpe::DomainRegistrar* registrar) {                   \
    if (host_abi_version == ::pomcpe::kDomainPluginAbiVersion && registrar != nullptr) \
      register_function(*registrar);                                                  \
    return ::pomcpe::kDomainPluginAbiVersion;                                         \
  }

#endif  // POMCPE_PLUGIN_H_
