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
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "domains/model.h"

namespace pomcpe {

struct ModelSourceOptions {
  std::string models_dir;  // empty: .pomdp files only inline
  // Largest .pomdp text accepted, inline or from a file.
  int64_t max_model_bytes = int64_t{8} << 20;
};

// INVALID_ARGUMENT / NOT_FOUND as MakeModel; for files also FAILED_PRECONDITION
// (no --models_dir), PERMISSION_DENIED (outside it) and RESOURCE_EXHAUSTED
// (over max_model_bytes, refused before the text is parsed).
absl::StatusOr<std::unique_ptr<Model>> LoadModel(absl::string_view domain,
                                                 absl::string_view params,
                                                 absl::string_view model_text,
                                                 const ModelSourceOptions& options);

// The SHA-256 of the .pomdp file a session names under --models_dir (empty
// when the model is built in or inline): what a restored session checks,
// so that it never continues on a file that changed under it. Errors as
// LoadModel's for the path.
absl::StatusOr<std::string> ModelFileSha256(absl::string_view domain, absl::string_view params,
                                            absl::string_view model_text,
                                            const ModelSourceOptions& options);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_MODEL_SOURCE_H_
