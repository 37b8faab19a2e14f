// Copyright 2026 The pomcpe Authors.

#include "server/model_source.h"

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
#include "port/quote.h"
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

}  // namespace

absl::StatusOr<std::unique_ptr<Model>> LoadModel(absl::string_view domain,
                                                 absl::string_view params,
                                                 absl::string_view model_text,
                                                 const ModelSourceOptions& options) {
  PomdpLimits limits;
  limits.max_file_bytes = options.max_model_bytes;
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
    return MakePomdpModelFromText(params, model_text, "<model_text>", limits);
  }
  if (domain != "pomdp_file") return MakeModel(domain, params);
  absl::StatusOr<std::map<std::string, std::string>> given = ParseDomainParams(params);
  if (!given.ok()) return given.status();
  if (options.models_dir.empty()) {
    return absl::FailedPreconditionError(
        "this server opens no model files (it was started without --models_dir); send the "
        "file's text in model_text instead");
  }
  absl::StatusOr<std::string> path = ResolveUnder(options.models_dir, (*given)["path"]);
  if (!path.ok()) return path.status();
  (*given)["path"] = *path;
  std::vector<std::string> items;
  for (const auto& [key, value] : *given) items.push_back(absl::StrCat(key, "=", value));
  return MakeModel(domain, absl::StrJoin(items, ","), limits);
}

absl::StatusOr<std::string> ModelFileSha256(absl::string_view domain, absl::string_view params,
                                            absl::string_view model_text,
                                            const ModelSourceOptions& options) {
  if (domain != "pomdp_file" || !model_text.empty() || options.models_dir.empty()) return "";
  absl::StatusOr<std::map<std::string, std::string>> given = ParseDomainParams(params);
  if (!given.ok()) return given.status();
  absl::StatusOr<std::string> path = ResolveUnder(options.models_dir, (*given)["path"]);
  if (!path.ok()) return path.status();
  std::ifstream in(*path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    return absl::UnavailableError(absl::StrCat("pomdp_file: cannot read ", Quote((*given)["path"])));
  }
  return Sha256(text.str());
}

}  // namespace pomcpe
