// Copyright 2026 The pomcpe Authors.

#include "server/model_source.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <system_error>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/registry.h"
#include "port/heap.h"
#include "port/quote.h"
#include "port/status_reason.h"
#include "server/digest.h"

namespace pomcpe {
namespace {

namespace fs = std::filesystem;

// `relative` resolved inside `dir`, following symlinks, or why it may not be.
absl::StatusOr<std::string> ResolveUnder(const std::string& dir, const std::string& relative) {
  if (relative.empty()) {
    return absl::InvalidArgumentError("pomdp_file: parameter path is required");
  }
  const fs::path path(relative);
  if (path.is_absolute()) {
    return absl::PermissionDeniedError(absl::StrCat(
        "pomdp_file: path must be relative to the server's --models_dir, got ", Quote(relative)));
  }
  for (const fs::path& part : path) {
    if (part == "..") {
      return absl::PermissionDeniedError(
          absl::StrCat("pomdp_file: path may not contain '..', got ", Quote(relative)));
    }
  }
  std::error_code error;
  const fs::path root = fs::canonical(dir, error);
  if (error) {
    return absl::FailedPreconditionError(
        absl::StrCat("the server's --models_dir is unusable: ", error.message()));
  }
  const fs::path target = fs::canonical(root / path, error);
  if (error) {
    return absl::NotFoundError(absl::StrCat("pomdp_file: no model ", Quote(relative),
                                            " under the server's --models_dir"));
  }
  // Symlinks are followed by canonical(); what they lead to must stay inside.
  const std::string root_text = root.string() + "/";
  if (target.string().compare(0, root_text.size(), root_text) != 0) {
    return absl::PermissionDeniedError(absl::StrCat(
        "pomdp_file: ", Quote(relative), " leads outside the server's --models_dir"));
  }
  return target.string();
}

// The file's bytes, refused over `max_bytes` before they are read.
absl::StatusOr<std::string> ReadModelFile(const std::string& path, const std::string& shown,
                                          int64_t max_bytes) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    return absl::InvalidArgumentError(
        absl::StrCat("pomdp_file: ", Quote(shown), " is not a regular file"));
  }
  const uintmax_t size = fs::file_size(path, error);
  if (error) {
    return absl::UnavailableError(absl::StrCat("pomdp_file: cannot read ", Quote(shown)));
  }
  if (size > static_cast<uintmax_t>(max_bytes)) {
    return absl::ResourceExhaustedError(
        absl::StrCat("pomdp_file: ", Quote(shown), " is ", size,
                     " bytes; this server takes at most ", max_bytes, " (--max_model_bytes)"));
  }
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in && !in.eof()) {
    return absl::UnavailableError(absl::StrCat("pomdp_file: cannot read ", Quote(shown)));
  }
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

}  // namespace

absl::StatusOr<ModelRecipe> FindModel(absl::string_view domain, absl::string_view params,
                                      absl::string_view model_text,
                                      const ModelSourceOptions& options) {
  ModelRecipe recipe;
  recipe.domain = std::string(domain);
  if (!model_text.empty()) {
    if (domain != "pomdp_file") {
      return absl::InvalidArgumentError(absl::StrCat(
          "model_text is the text of a .pomdp file, for domain pomdp_file, not ", Quote(domain)));
    }
    if (static_cast<int64_t>(model_text.size()) > options.max_model_bytes) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "model_text is ", model_text.size(), " bytes; this server takes at most ",
          options.max_model_bytes, " (--max_model_bytes)"));
    }
    recipe.params = std::string(params);
    recipe.text = std::string(model_text);
    recipe.name = "<model_text>";
    return recipe;
  }
  recipe.params = std::string(params);
  if (domain != "pomdp_file") return recipe;
  absl::StatusOr<std::map<std::string, std::string>> given = ParseDomainParams(params);
  if (!given.ok()) return given.status();
  if (options.models_dir.empty()) {
    return absl::FailedPreconditionError(
        "this server opens no model files (it was started without --models_dir); send the "
        "file's text in model_text instead");
  }
  const std::string relative = (*given)["path"];
  absl::StatusOr<std::string> path = ResolveUnder(options.models_dir, relative);
  if (!path.ok()) return path.status();
  absl::StatusOr<std::string> text = ReadModelFile(*path, relative, options.max_model_bytes);
  if (!text.ok()) return text.status();
  given->erase("path");
  std::vector<std::string> items;
  for (const auto& [key, value] : *given) items.push_back(absl::StrCat(key, "=", value));
  recipe.params = absl::StrJoin(items, ",");
  recipe.text = *std::move(text);
  // Parse errors start with the name: the client's path, quoted when it is
  // long or unusual, never the server's directory.
  const std::string quoted = Quote(relative);
  recipe.name = quoted == absl::StrCat("'", relative, "'") ? relative : quoted;
  recipe.file_sha256 = Sha256(recipe.text);
  return recipe;
}

absl::StatusOr<std::unique_ptr<Model>> BuildModel(
    const ModelRecipe& recipe, const ModelSourceOptions& options,
    const std::function<absl::Status()>& interrupted) {
  if (recipe.domain != "pomdp_file") return MakeModel(recipe.domain, recipe.params);
  // The limits of the text at hand, not of the largest one the server
  // takes: what a model may cost grows with the bytes that describe it
  // (docs/hardening.md), so a text of 100 bytes cannot ask for the memory
  // of one of 8 MiB. Every classic file loads under its own size's limits.
  PomdpLimits limits = PomdpLimits::ForModelBytes(
      std::min<int64_t>(static_cast<int64_t>(recipe.text.size()), options.max_model_bytes));
  limits.interrupted = interrupted;
  absl::StatusOr<std::unique_ptr<Model>> model =
      MakePomdpModelFromText(recipe.params, recipe.text, recipe.name, limits);
  if (!model.ok() && IsAtServerLimit(model.status())) {
    return Extended(model.status(),
                    absl::StrCat(" (the limits grow with the model's text: this one's ",
                                 recipe.text.size(), " bytes allow ", limits.max_states,
                                 " states, ", limits.max_rows, " rows of T or O and ",
                                 limits.max_nonzeros, " non-zero entries; docs/hardening.md)"));
  }
  // Parsing a file builds its matrices in scratch structures and frees them:
  // from a big file, hundreds of MB that glibc would keep from the system.
  ReleaseFreeHeapMemory();
  return model;
}

}  // namespace pomcpe
