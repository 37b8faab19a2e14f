// Copyright 2026 The pomcpe Authors.

#include "server/server.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/resource_quota.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace pomcpe {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(flag, ": cannot read ", path));
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": ", path, " is not a PEM file"));
  }
  return text.str();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const TlsFiles& tls) {
  if (tls.cert.empty() && tls.key.empty()) {
    if (!tls.client_ca.empty()) {
      return absl::InvalidArgumentError("--tls_client_ca needs --tls_cert and --tls_key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (tls.cert.empty() || tls.key.empty()) {
    return absl::InvalidArgumentError("TLS needs both --tls_cert and --tls_key");
  }
  absl::StatusOr<std::string> cert = ReadPem(tls.cert, "--tls_cert");
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem(tls.key, "--tls_key");
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({*key, *cert});
  if (!tls.client_ca.empty()) {
    absl::StatusOr<std::string> ca = ReadPem(tls.client_ca, "--tls_client_ca");
    if (!ca.ok()) return ca.status();
    options.pem_root_certs = *ca;
    options.client_certificate_request =
        GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

}  // namespace

absl::StatusOr<RunningServer> StartServer(const std::string& address, ServiceLimits limits,
                                          int threads, const TlsFiles& tls) {
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = Credentials(tls);
  if (!credentials.ok()) return credentials.status();
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  RunningServer out;
  out.service = std::make_unique<PlannerService>(limits);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, *credentials, &out.port);
  builder.RegisterService(out.service.get());
  // gRPC sets SO_REUSEPORT by default, so a second server on a taken port
  // starts "successfully" and the kernel splits the connections between the
  // two (found when stale servers skewed a load measurement). One server
  // per port: the second must fail to listen.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // An inline .pomdp model may be larger than gRPC's default 4 MiB message.
  const int64_t max_message =
      std::max<int64_t>(int64_t{4} << 20, limits.models.max_model_bytes + (int64_t{1} << 20));
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<int64_t>(max_message, std::numeric_limits<int>::max())));
  if (threads > 0) {
    grpc::ResourceQuota quota("pomcpe");
    quota.SetMaxThreads(threads);
    builder.SetResourceQuota(quota);
  }
  out.server = builder.BuildAndStart();
  if (out.server == nullptr || out.port == 0) {
    return absl::UnavailableError(absl::StrCat("could not listen on ", address));
  }
  out.server->GetHealthCheckService()->SetServingStatus("pomcpe.v1.Planner", true);
  return out;
}

}  // namespace pomcpe
