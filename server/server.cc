// Copyright 2026 The pomcpe Authors.

#include "server/server.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/resource_quota.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace pomcpe {

absl::StatusOr<RunningServer> StartServer(const std::string& address, ServiceLimits limits,
                                          int threads) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  RunningServer out;
  out.service = std::make_unique<PlannerService>(limits);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, grpc::InsecureServerCredentials(), &out.port);
  builder.RegisterService(out.service.get());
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
