// Copyright 2026 The pomcpe Authors.
//
// One model instance for every session that asks for the same model. A
// model is immutable and thread-safe (pomcpe/model.h), so sessions can share
// it, and what is built per model is then built once: the belief bound that
// the default leaf value takes (planner/belief_bound_cache.h) costs up to a
// second on the classic .pomdp files, and a big file's matrices are held
// once, not once per session.
//
// Two requests name the same model when they have the same domain and
// parameters and, for a .pomdp file, the same text (by SHA-256): a file that
// changed on disk is a new model, while sessions already on the old one keep
// it. Only weak references are held, so a model lives exactly as long as a
// session (or any other holder) uses it.

#ifndef POMCPE_SERVER_SHARED_MODELS_H_
#define POMCPE_SERVER_SHARED_MODELS_H_

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "pomcpe/model.h"
#include "port/mutex.h"
#include "server/model_source.h"

namespace pomcpe {

class SharedModels {
 public:
  explicit SharedModels(ModelSourceOptions options) : options_(std::move(options)) {}
  // Empties the map under mu_: the callers' threads (a server's) wrote it
  // under mu_, and the thread sanitizer sees that order only through the
  // lock, not through the server's shutdown.
  ~SharedModels();

  // The model `domain` / `params` / `model_text` name, as FindModel and
  // BuildModel (server/model_source.h) find and build it, errors included; the
  // instance another caller holds when there is one. Two callers that both
  // find none build it both and get the first one kept. `file_sha256` (may
  // be null) receives the recipe's. Thread-safe.
  absl::StatusOr<std::shared_ptr<const Model>> Load(
      absl::string_view domain, absl::string_view params, absl::string_view model_text,
      const std::function<absl::Status()>& interrupted = nullptr,
      std::string* file_sha256 = nullptr);

  // Models held by some caller now (for tests and metrics).
  int live() const;

  const ModelSourceOptions& options() const { return options_; }

 private:
  const ModelSourceOptions options_;
  mutable Mutex mu_;
  // Keyed by domain, parameters and SHA-256 of the text.
  absl::flat_hash_map<std::string, std::weak_ptr<const Model>> models_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SHARED_MODELS_H_
