// Copyright 2026 The pomcpe Authors.

#include "server/shared_models.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "server/digest.h"

namespace pomcpe {

absl::StatusOr<std::shared_ptr<const Model>> SharedModels::Load(
    absl::string_view domain, absl::string_view params, absl::string_view model_text,
    const std::function<absl::Status()>& interrupted, std::string* file_sha256) {
  if (file_sha256 != nullptr) file_sha256->clear();
  absl::StatusOr<ModelRecipe> recipe = FindModel(domain, params, model_text, options_);
  if (!recipe.ok()) return recipe.status();
  if (file_sha256 != nullptr) *file_sha256 = recipe->file_sha256;
  // A file's digest is the recipe's; inline text has none yet.
  std::string digest = recipe->file_sha256;
  if (digest.empty() && !recipe->text.empty()) digest = Sha256(recipe->text);
  // Length-prefixed parts: no domain or parameter text can imitate another
  // key.
  const std::string key = absl::StrCat(recipe->domain.size(), ":", recipe->domain,
                                       recipe->params.size(), ":", recipe->params, digest);
  {
    MutexLock lock(&mu_);
    auto found = models_.find(key);
    if (found != models_.end()) {
      if (std::shared_ptr<const Model> model = found->second.lock()) return model;
      models_.erase(found);
    }
  }
  absl::StatusOr<std::unique_ptr<Model>> built = BuildModel(*recipe, options_, interrupted);
  if (!built.ok()) return built.status();
  std::shared_ptr<const Model> model = *std::move(built);
  MutexLock lock(&mu_);
  // Forget the models no one holds any more, so the map stays as small as
  // the set of models in use.
  absl::erase_if(models_, [](const auto& entry) { return entry.second.expired(); });
  auto [it, inserted] = models_.emplace(key, model);
  if (!inserted) {
    if (std::shared_ptr<const Model> kept = it->second.lock()) return kept;
    it->second = model;
  }
  return model;
}

SharedModels::~SharedModels() {
  MutexLock lock(&mu_);
  models_.clear();
}

int SharedModels::live() const {
  MutexLock lock(&mu_);
  int n = 0;
  for (const auto& [key, model] : models_) n += model.expired() ? 0 : 1;
  return n;
}

}  // namespace pomcpe
