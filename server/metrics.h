// Copyright 2026 The pomcpe Authors.
//
// The server's Prometheus metrics (--metrics_address), in prometheus-cpp's
// registry, served as Prometheus's text format at /metrics:
//
//   pomcpe_rpcs_total{method, code}            counter: calls ended, by code name
//   pomcpe_rpc_duration_seconds{method}        histogram: a call's time in the server
//   pomcpe_plan_overshoot_seconds              histogram: a Plan's answer past its
//                                              time budget (0 when on time)
//   pomcpe_search_slot_wait_seconds            histogram: a search's wait for a core
//   pomcpe_simulations_total                   counter: simulations run by Plans
//   pomcpe_store_operations_total{operation, code}  counter: session-store calls
//   pomcpe_store_operation_duration_seconds{operation}  histogram: their latency
//   pomcpe_sessions                            gauge: sessions held in memory
//   pomcpe_tree_nodes                          gauge: their trees' belief nodes
//   process_resident_memory_bytes              gauge: the server's RSS
//   process_cpu_seconds_total                  counter: its user + system CPU time
//
// The gauges are read when scraped. Thread safety: every method may be
// called from any thread.

#ifndef POMCPE_SERVER_METRICS_H_
#define POMCPE_SERVER_METRICS_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "grpcpp/support/status.h"

namespace prometheus {
class Collectable;
class Counter;
class Exposer;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace pomcpe {

// What the service records of its calls. A server without metrics records
// them in a NullMetrics, so that no call site asks whether there are any.
class CallMetrics {
 public:
  virtual ~CallMetrics() = default;

  // A call of `method` ended with `code` after `seconds` in the server.
  virtual void Rpc(const char* method, grpc::StatusCode code, double seconds) = 0;
  virtual void PlanOvershoot(double seconds) = 0;
  virtual void SearchSlotWait(double seconds) = 0;
  virtual void Simulations(int64_t count) = 0;

  // What the server holds, asked at each scrape: sessions, tree nodes, and
  // the distinct models its sessions share (server/shared_models.h).
  struct Held {
    int64_t sessions = 0;
    int64_t tree_nodes = 0;
    int64_t models = 0;
  };
  virtual void SetHeld(std::function<Held()> held) = 0;
};

class NullMetrics final : public CallMetrics {
 public:
  void Rpc(const char*, grpc::StatusCode, double) override {}
  void PlanOvershoot(double) override {}
  void SearchSlotWait(double) override {}
  void Simulations(int64_t) override {}
  void SetHeld(std::function<Held()>) override {}
};

class ServerMetrics final : public CallMetrics {
 public:
  ServerMetrics();
  ~ServerMetrics() override;
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  void Rpc(const char* method, grpc::StatusCode code, double seconds) override;
  void PlanOvershoot(double seconds) override;
  void SearchSlotWait(double seconds) override;
  void Simulations(int64_t count) override;
  void SetHeld(std::function<Held()> held) override;
  // A session-store `operation` ended with `code` after `seconds`
  // (server/metered_store.h).
  void StoreOperation(const char* operation, absl::StatusCode code, double seconds);

  // What an exposer serves: the registry and the scrape-time values.
  std::vector<std::shared_ptr<prometheus::Collectable>> Collectables() const;

 private:
  class ScrapeTime;

  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<ScrapeTime> scrape_time_;
  prometheus::Family<prometheus::Counter>* rpcs_;
  prometheus::Family<prometheus::Histogram>* rpc_duration_;
  prometheus::Histogram* plan_overshoot_;
  prometheus::Histogram* search_slot_wait_;
  prometheus::Counter* simulations_;
  prometheus::Family<prometheus::Counter>* store_operations_;
  prometheus::Family<prometheus::Histogram>* store_duration_;
};

// Serves `metrics` over HTTP at `address` (HOST:PORT; port 0 picks one).
// The exposer serves until it is destroyed. UNAVAILABLE when it cannot
// listen there.
struct MetricsEndpoint {
  MetricsEndpoint();
  ~MetricsEndpoint();
  MetricsEndpoint(MetricsEndpoint&&);
  MetricsEndpoint& operator=(MetricsEndpoint&&);

  std::unique_ptr<prometheus::Exposer> exposer;
  int port = 0;  // the bound port
};
absl::StatusOr<MetricsEndpoint> ServeMetrics(const std::string& address,
                                             const std::shared_ptr<ServerMetrics>& metrics);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_METRICS_H_
