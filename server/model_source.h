// Copyright 2026 The pomcpe Authors.
//
// Where a session's model comes from: a built-in domain by name, a .pomdp file
// under the server's --models_dir (params path=RELATIVE/PATH), or a .pomdp
// file's text sent inline. A client names files only inside --models_dir: an
// absolute path, a '..' component, or a symlink that resolves outside it is
// refused, and with no --models_dir no file is opened at all.

#ifndef POMCPE_SERVER_MODEL_SOURCE_H_
#define POMCPE_SERVER_MODEL_SOURCE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "pomcpe/model.h"

namespace pomcpe {

struct ModelSourceOptions {
  std::string models_dir;  // empty: .pomdp files only inline
  // Largest .pomdp text accepted, inline or from a file. What a model may
  // hold and cost to load scales with it: PomdpLimits::ForModelBytes.
  int64_t max_model_bytes = int64_t{8} << 20;
};

// What builds a model, found before it is built: a built-in domain and its
// parameters, or a .pomdp text (read from --models_dir or sent inline) and
// the parameters left for its parser.
struct ModelRecipe {
  std::string domain;
  std::string params;  // for a file: without path=
  std::string text;    // a .pomdp file's contents; empty for a built-in domain
  std::string name;    // how errors name the text: the client's path or <model_text>
  // The SHA-256 of a file under --models_dir, else empty: what a restored
  // session checks, so that it never continues on a file that changed under
  // it.
  std::string file_sha256;
};

// INVALID_ARGUMENT when model_text comes with a domain other than pomdp_file;
// for files also FAILED_PRECONDITION (no --models_dir), PERMISSION_DENIED
// (outside it), NOT_FOUND and RESOURCE_EXHAUSTED (over max_model_bytes,
// refused before the text is read). Errors name a file by the path the
// client gave, never by where it is on the server.
absl::StatusOr<ModelRecipe> FindModel(absl::string_view domain, absl::string_view params,
                                      absl::string_view model_text,
                                      const ModelSourceOptions& options);

// Builds `recipe`'s model: INVALID_ARGUMENT / NOT_FOUND as MakeModel and the
// .pomdp parser. `interrupted` (may be empty) is asked as the load goes; its
// non-OK status ends the load.
absl::StatusOr<std::unique_ptr<Model>> BuildModel(
    const ModelRecipe& recipe, const ModelSourceOptions& options,
    const std::function<absl::Status()>& interrupted = nullptr);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_MODEL_SOURCE_H_
