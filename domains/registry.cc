// Copyright 2026 The pomcpe Authors.

#include "domains/registry.h"

#include <functional>
#include <optional>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "domains/long_hallway.h"
#include "domains/plugins.h"
#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/rocksample.h"
#include "domains/tiger.h"
#include "port/quote.h"

namespace pomcpe {
namespace {

using Params = std::map<std::string, std::string>;

std::optional<DomainInfo> FindDomain(absl::string_view name) {
  for (DomainInfo& info : AllDomains()) {
    if (info.name == name) return std::move(info);
  }
  return std::nullopt;
}

// Fills in defaults and rejects parameters the domain does not have.
absl::StatusOr<Params> Complete(const DomainInfo& info, Params given) {
  std::vector<std::string> allowed;
  for (const DomainParameter& p : info.parameters) allowed.push_back(p.name);
  for (const auto& [key, value] : given) {
    bool known = false;
    for (const DomainParameter& p : info.parameters) known |= p.name == key;
    if (!known) {
      return absl::InvalidArgumentError(absl::StrCat(
          info.name, ": unknown parameter ", Quote(key), "; allowed: ",
          allowed.empty() ? "none" : absl::StrJoin(allowed, ", ")));
    }
  }
  for (const DomainParameter& p : info.parameters) given.emplace(p.name, p.default_value);
  return given;
}

absl::StatusOr<int> IntParam(const DomainInfo& info, const Params& params,
                             const std::string& key, int lo, int hi) {
  int value = 0;
  const std::string& text = params.at(key);
  if (!absl::SimpleAtoi(text, &value) || value < lo || value > hi) {
    return absl::InvalidArgumentError(absl::StrCat(info.name, ": parameter ", key,
                                                   " must be an integer in [", lo, ", ",
                                                   hi, "], got ", Quote(text)));
  }
  return value;
}

absl::StatusOr<std::unique_ptr<Model>> MakeLongHallway(const DomainInfo& info,
                                                       const Params& p) {
  absl::StatusOr<int> k1 = IntParam(info, p, "k1", 0, 1000);
  if (!k1.ok()) return k1.status();
  absl::StatusOr<int> k2 = IntParam(info, p, "k2", 0, 1000);
  if (!k2.ok()) return k2.status();
  const std::string start = absl::AsciiStrToUpper(p.at("start"));
  if (start != "A" && start != "E") {
    return absl::InvalidArgumentError(absl::StrCat(
        "long_hallway: parameter start must be A or E, got ", Quote(p.at("start"))));
  }
  return std::make_unique<LongHallway>(*k1, *k2, start == "E");
}

absl::StatusOr<std::unique_ptr<Model>> MakeTiger(const DomainInfo& info,
                                                 const Params& p) {
  double accuracy = 0;
  if (!absl::SimpleAtod(p.at("accuracy"), &accuracy) || !(accuracy >= 0.5) ||
      !(accuracy <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(info.name, ": parameter accuracy must be a number in [0.5, 1], got '",
                     p.at("accuracy"), "'"));
  }
  const std::string& rollout = p.at("rollout");
  if (rollout != "random" && rollout != "mdp") {
    return absl::InvalidArgumentError(absl::StrCat(
        info.name, ": parameter rollout must be random or mdp, got ", Quote(rollout)));
  }
  return std::make_unique<Tiger>(accuracy, rollout == "mdp");
}

absl::StatusOr<std::unique_ptr<Model>> MakeRockSample(const DomainInfo& info,
                                                      const Params& p) {
  absl::StatusOr<int> n = IntParam(info, p, "n", 1, RockSample::kMaxSize);
  if (!n.ok()) return n.status();
  absl::StatusOr<int> k = IntParam(info, p, "k", 1, RockSample::kMaxRocks);
  if (!k.ok()) return k.status();
  const std::string& rollout = p.at("rollout");
  if (rollout != "preferred" && rollout != "random") {
    return absl::InvalidArgumentError(absl::StrCat(
        info.name, ": parameter rollout must be preferred or random, got ", Quote(rollout)));
  }
  absl::StatusOr<RockSample> model = RockSample::Create(*n, *k, rollout == "preferred");
  if (!model.ok()) return model.status();
  return std::make_unique<RockSample>(std::move(*model));
}

// The model from a parsed (or failed) file, with the sampler and rollout
// parameters.
absl::StatusOr<std::unique_ptr<Model>> MakeFileModel(const DomainInfo& info, const Params& p,
                                                     absl::StatusOr<Pomdp> pomdp,
                                                     const PomdpLimits& limits) {
  if (!pomdp.ok()) return pomdp.status();
  absl::StatusOr<RowSampling> sampling = ParseRowSampling(p.at("sampler"));
  if (!sampling.ok()) return sampling.status();
  FileModelOptions options;
  options.sampling = *sampling;
  const std::string& rollout = p.at("rollout");
  if (rollout != "random" && rollout != "mdp") {
    return absl::InvalidArgumentError(absl::StrCat(
        info.name, ": parameter rollout must be random or mdp, got ", Quote(rollout)));
  }
  options.mdp_rollout = rollout == "mdp";
  options.limits = limits;
  absl::StatusOr<std::unique_ptr<FileModel>> model =
      FileModel::Create(*std::move(pomdp), options);
  if (!model.ok()) return model.status();
  return std::unique_ptr<Model>(*std::move(model));
}

absl::StatusOr<std::unique_ptr<Model>> MakePomdpFile(const DomainInfo& info, const Params& p,
                                                     const PomdpLimits& limits) {
  const std::string& path = p.at("path");
  if (path.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        info.name, ": parameter path is required (path=FILE.pomdp), or send the file's text"));
  }
  return MakeFileModel(info, p, ReadPomdpFile(path, limits), limits);
}

}  // namespace

absl::StatusOr<RowSampling> ParseRowSampling(absl::string_view name) {
  if (name == "alias") return RowSampling::kAlias;
  if (name == "cumulative") return RowSampling::kCumulative;
  return absl::InvalidArgumentError(absl::StrCat(
      "pomdp_file: parameter sampler must be alias or cumulative, got ", Quote(name)));
}

const std::vector<DomainInfo>& BuiltinDomains() {
  static const auto* domains = new std::vector<DomainInfo>{
      {"long_hallway",
       "Pokharel's Long Hallway: two identical hallways, information only in room F",
       {{"k1", "1", "rooms between the junction D and the top junction K"},
        {"k2", "1", "rooms between the start room A and the junction D"},
        {"start", "A", "A (room A facing north) or E (room E facing west)"}},
       /*plugin=*/""},
      {"tiger",
       "Tiger (Kaelbling, Littman & Cassandra 1998)",
       {{"accuracy", "0.85", "probability that listening hears the tiger's side"},
        {"rollout", "mdp",
         "rollout policy: mdp (the fully observed MDP's greedy policy: open the door "
         "without the tiger) or random"}},
       /*plugin=*/""},
      {"rocksample",
       "RockSample(n, k) (Smith & Simmons 2004), published layouts for (7,8), (11,11) and (15,15)",
       {{"n", "7", "grid size"},
        {"k", "8", "number of rocks"},
        {"rollout", "preferred",
         "rollout policy: preferred (Silver & Veness's preferred actions) or random"}},
       /*plugin=*/""},
      {"pomdp_file",
       "any finite POMDP in Cassandra's .pomdp format; no terminal states, episodes "
       "end at the step limit",
       {{"path", "", "the .pomdp file (required; on a server, relative to --models_dir)"},
        {"sampler", "alias", "row sampling: alias (O(1) tables) or cumulative (binary search)"},
        {"rollout", "mdp", "rollout policy: random, or mdp (the greedy policy of the "
                              "fully observable MDP, by value iteration at load)"}},
       /*plugin=*/""},
  };
  return *domains;
}

std::vector<DomainInfo> AllDomains() {
  std::vector<DomainInfo> all = BuiltinDomains();
  for (DomainInfo& d : PluginDomains()) all.push_back(std::move(d));
  return all;
}

absl::StatusOr<std::map<std::string, std::string>> ParseDomainParams(
    absl::string_view text) {
  Params params;
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    const size_t eq = item.find('=');
    if (eq == absl::string_view::npos) {
      return absl::InvalidArgumentError(absl::StrCat(
          "domain parameters: expected key=value, got ", Quote(item)));
    }
    const std::string key(absl::StripAsciiWhitespace(item.substr(0, eq)));
    const std::string value(absl::StripAsciiWhitespace(item.substr(eq + 1)));
    if (key.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("domain parameters: empty key in ", Quote(item)));
    }
    if (!params.emplace(key, value).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("domain parameters: ", Quote(key), " given twice"));
    }
  }
  return params;
}

absl::StatusOr<std::unique_ptr<Model>> MakeModel(absl::string_view name,
                                                 absl::string_view params_text,
                                                 const PomdpLimits& limits) {
  const std::optional<DomainInfo> info = FindDomain(name);
  if (!info.has_value()) {
    std::vector<std::string> names;
    for (const DomainInfo& d : AllDomains()) names.push_back(d.name);
    return absl::NotFoundError(absl::StrCat("unknown domain ", Quote(name),
                                            "; available: ", absl::StrJoin(names, ", ")));
  }
  absl::StatusOr<Params> given = ParseDomainParams(params_text);
  if (!given.ok()) return given.status();
  absl::StatusOr<Params> params = Complete(*info, *std::move(given));
  if (!params.ok()) return params.status();
  if (!info->plugin.empty()) return MakePluginModel(info->name, *params);
  if (info->name == "long_hallway") return MakeLongHallway(*info, *params);
  if (info->name == "tiger") return MakeTiger(*info, *params);
  if (info->name == "pomdp_file") return MakePomdpFile(*info, *params, limits);
  return MakeRockSample(*info, *params);
}

absl::StatusOr<std::unique_ptr<Model>> MakePomdpModelFromText(absl::string_view params_text,
                                                              absl::string_view text,
                                                              absl::string_view name,
                                                              const PomdpLimits& limits) {
  const std::optional<DomainInfo> info = FindDomain("pomdp_file");
  absl::StatusOr<Params> given = ParseDomainParams(params_text);
  if (!given.ok()) return given.status();
  if (given->count("path") > 0) {
    return absl::InvalidArgumentError(
        "pomdp_file: give either path= or the file's text, not both");
  }
  absl::StatusOr<Params> params = Complete(*info, *std::move(given));
  if (!params.ok()) return params.status();
  return MakeFileModel(*info, *params, ParsePomdp(text, name, limits), limits);
}

}  // namespace pomcpe
