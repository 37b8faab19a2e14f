// Copyright 2026 The pomcpe Authors.

#include "server/metrics.h"

#include <sys/resource.h>
#include <unistd.h>

#include <exception>
#include <fstream>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "port/mutex.h"
#include "prometheus/collectable.h"
#include "prometheus/counter.h"
#include "prometheus/exposer.h"
#include "prometheus/family.h"
#include "prometheus/histogram.h"
#include "prometheus/metric_family.h"
#include "prometheus/registry.h"

namespace pomcpe {
namespace {

// gRPC's own names for its codes, as clients and dashboards know them.
const char* CodeName(grpc::StatusCode code) {
  static const char* const kNames[] = {
      "OK",      "CANCELLED",          "UNKNOWN",        "INVALID_ARGUMENT",
      "DEADLINE_EXCEEDED", "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED",
      "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE",
      "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  const int i = static_cast<int>(code);
  return i >= 0 && i < static_cast<int>(std::size(kNames)) ? kNames[i] : "UNKNOWN";
}

// From half a millisecond (a cheap call) to a minute (--max_budget).
prometheus::Histogram::BucketBoundaries DurationBuckets() {
  return {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
}

// Lateness is milliseconds when all is well.
prometheus::Histogram::BucketBoundaries LatenessBuckets() {
  return {0.0001, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1};
}

prometheus::MetricFamily One(const char* name, const char* help, prometheus::MetricType type,
                             double value) {
  prometheus::MetricFamily family;
  family.name = name;
  family.help = help;
  family.type = type;
  prometheus::ClientMetric metric;
  if (type == prometheus::MetricType::Counter) {
    metric.counter.value = value;
  } else {
    metric.gauge.value = value;
  }
  family.metric.push_back(metric);
  return family;
}

double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec / 1e6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

// The values that are read when scraped rather than counted as they happen.
class ServerMetrics::ScrapeTime : public prometheus::Collectable {
 public:
  void Set(std::function<Held()> held) {
    MutexLock lock(&mu_);
    held_ = std::move(held);
  }
  std::vector<prometheus::MetricFamily> Collect() const override {
    Held held;
    {
      MutexLock lock(&mu_);
      if (held_) held = held_();
    }
    using prometheus::MetricType;
    return {One("pomcpe_sessions", "Sessions held in memory.", MetricType::Gauge,
                static_cast<double>(held.sessions)),
            One("pomcpe_tree_nodes", "Belief nodes in the search trees held.", MetricType::Gauge,
                static_cast<double>(held.tree_nodes)),
            One("pomcpe_models", "Distinct models in use; sessions of one model share it.",
                MetricType::Gauge, static_cast<double>(held.models)),
            One("process_resident_memory_bytes", "Resident memory size in bytes.",
                MetricType::Gauge, ResidentBytes()),
            One("process_cpu_seconds_total", "Total user and system CPU time in seconds.",
                MetricType::Counter, CpuSeconds())};
  }

 private:
  mutable Mutex mu_;
  std::function<Held()> held_ ABSL_GUARDED_BY(mu_);
};

ServerMetrics::ServerMetrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      scrape_time_(std::make_shared<ScrapeTime>()) {
  rpcs_ = &prometheus::BuildCounter()
               .Name("pomcpe_rpcs_total")
               .Help("Planner calls ended, by method and status code.")
               .Register(*registry_);
  rpc_duration_ = &prometheus::BuildHistogram()
                       .Name("pomcpe_rpc_duration_seconds")
                       .Help("Time a Planner call spent in the server, by method.")
                       .Register(*registry_);
  plan_overshoot_ = &prometheus::BuildHistogram()
                         .Name("pomcpe_plan_overshoot_seconds")
                         .Help("How long after its time budget a Plan answered (0 if on time).")
                         .Register(*registry_)
                         .Add({}, LatenessBuckets());
  search_slot_wait_ = &prometheus::BuildHistogram()
                           .Name("pomcpe_search_slot_wait_seconds")
                           .Help("How long a search waited for a core (--search_slots).")
                           .Register(*registry_)
                           .Add({}, DurationBuckets());
  simulations_ = &prometheus::BuildCounter()
                      .Name("pomcpe_simulations_total")
                      .Help("Simulations run by Plans and PlanStreams.")
                      .Register(*registry_)
                      .Add({});
  store_operations_ = &prometheus::BuildCounter()
                           .Name("pomcpe_store_operations_total")
                           .Help("Session-store operations ended, by operation and status code.")
                           .Register(*registry_);
  store_duration_ = &prometheus::BuildHistogram()
                         .Name("pomcpe_store_operation_duration_seconds")
                         .Help("Session-store operation latency, by operation.")
                         .Register(*registry_);
}

ServerMetrics::~ServerMetrics() = default;

void ServerMetrics::Rpc(const char* method, grpc::StatusCode code, double seconds) {
  // Family::Add returns the existing child for labels it has seen.
  rpcs_->Add({{"method", method}, {"code", CodeName(code)}}).Increment();
  // The boundaries are copied only when a method is first seen.
  static const prometheus::Histogram::BucketBoundaries kBuckets = DurationBuckets();
  rpc_duration_->Add({{"method", method}}, kBuckets).Observe(seconds);
}

void ServerMetrics::PlanOvershoot(double seconds) { plan_overshoot_->Observe(seconds > 0 ? seconds : 0); }
void ServerMetrics::SearchSlotWait(double seconds) { search_slot_wait_->Observe(seconds); }
void ServerMetrics::Simulations(int64_t count) {
  simulations_->Increment(static_cast<double>(count));
}
void ServerMetrics::StoreOperation(const char* operation, absl::StatusCode code,
                                   double seconds) {
  // absl::StatusCode has gRPC's numbering.
  store_operations_->Add({{"operation", operation}, {"code", CodeName(static_cast<grpc::StatusCode>(code))}})
      .Increment();
  static const prometheus::Histogram::BucketBoundaries kBuckets = LatenessBuckets();
  store_duration_->Add({{"operation", operation}}, kBuckets).Observe(seconds);
}

void ServerMetrics::SetHeld(std::function<Held()> held) { scrape_time_->Set(std::move(held)); }

std::vector<std::shared_ptr<prometheus::Collectable>> ServerMetrics::Collectables() const {
  return {registry_, scrape_time_};
}

MetricsEndpoint::MetricsEndpoint() = default;
MetricsEndpoint::~MetricsEndpoint() = default;
MetricsEndpoint::MetricsEndpoint(MetricsEndpoint&&) = default;
MetricsEndpoint& MetricsEndpoint::operator=(MetricsEndpoint&&) = default;

absl::StatusOr<MetricsEndpoint> ServeMetrics(const std::string& address,
                                             const std::shared_ptr<ServerMetrics>& metrics) {
  MetricsEndpoint endpoint;
  try {
    // civetweb reports a port it cannot take by throwing.
    endpoint.exposer = std::make_unique<prometheus::Exposer>(address, /*num_threads=*/1);
  } catch (const std::exception& e) {
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on ", address, ": ", e.what()));
  }
  for (const std::shared_ptr<prometheus::Collectable>& c : metrics->Collectables()) {
    endpoint.exposer->RegisterCollectable(c);
  }
  const std::vector<int> ports = endpoint.exposer->GetListeningPorts();
  endpoint.port = ports.empty() ? 0 : ports.front();
  return endpoint;
}

}  // namespace pomcpe
