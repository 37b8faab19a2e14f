// Copyright 2026 The pomcpe Authors.

#include "pomcpe/client/connection.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"

namespace pomcpe {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || text.str().find("-----BEGIN") == std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": cannot read a PEM file at ", path));
  }
  return text.str();
}

}  // namespace

SessionHandle SessionHandle::Parse(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return {text, ""};
  return {text.substr(0, colon), text.substr(colon + 1)};
}

absl::StatusOr<std::unique_ptr<Connection>> Connection::Open(const ConnectionOptions& options) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_ca.empty()) {
    grpc::SslCredentialsOptions ssl;
    absl::StatusOr<std::string> ca = ReadPem(options.tls_ca, "--tls_ca");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
    if (!options.tls_cert.empty()) {
      absl::StatusOr<std::string> cert = ReadPem(options.tls_cert, "--tls_cert");
      if (!cert.ok()) return cert.status();
      absl::StatusOr<std::string> key = ReadPem(options.tls_key, "--tls_key");
      if (!key.ok()) return key.status();
      ssl.pem_cert_chain = *cert;
      ssl.pem_private_key = *key;
    }
    credentials = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  if (options.own_connection) {
    static std::atomic<int> channels{0};
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    args.SetInt("pomcpe.channel", channels.fetch_add(1));  // distinct args: distinct channels
  }
  return std::unique_ptr<Connection>(
      new Connection(options, grpc::CreateCustomChannel(options.address, credentials, args)));
}

Connection::Connection(ConnectionOptions options, std::shared_ptr<grpc::Channel> channel)
    : options_(std::move(options)),
      channel_(std::move(channel)),
      api_(pomcpe::v1::Planner::NewStub(channel_)) {}

std::unique_ptr<grpc::ClientContext> Connection::Context(
    const std::vector<std::string>& session_tokens) const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (!options_.auth_token.empty()) {
    context->AddMetadata("authorization", "Bearer " + options_.auth_token);
  }
  for (const std::string& t : session_tokens) {
    if (!t.empty()) context->AddMetadata("pomcpe-session-token", t);
  }
  context->set_deadline(std::chrono::system_clock::now() +
                        absl::ToChronoMilliseconds(options_.timeout));
  context->set_wait_for_ready(options_.wait_for_server);
  return context;
}

bool Connection::Retryable(grpc::StatusCode code) {
  // CANCELLED is never ours here (these contexts are not cancelled): a
  // proxy reset the stream, as nginx does for a call that reached a replica
  // just as it began to shut down. Like UNAVAILABLE, the call did not
  // happen, or (an Advance with its step) repeating it applies nothing.
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::CANCELLED;
}

grpc::Status Connection::Retry(
    const std::vector<std::string>& session_tokens,
    const std::function<grpc::Status(grpc::ClientContext*)>& call) const {
  const absl::Time give_up = absl::Now() + options_.retry_for;
  thread_local std::minstd_rand jitter(std::random_device{}());
  absl::Duration wait = absl::Milliseconds(50);
  while (true) {
    grpc::Status status = call(Context(session_tokens).get());
    if (!Retryable(status.error_code())) return status;
    const absl::Time now = absl::Now();
    if (now >= give_up) return status;
    // Full jitter: many clients of a replica that died come back spread out.
    const absl::Duration pause =
        std::min(give_up - now, wait * std::uniform_real_distribution<double>(0.5, 1.0)(jitter));
    std::this_thread::sleep_for(absl::ToChronoNanoseconds(pause));
    wait = std::min(wait * 2, absl::Seconds(1));
  }
}

}  // namespace pomcpe
