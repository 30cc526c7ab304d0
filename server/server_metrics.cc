#include "server/server_metrics.h"

#include <exception>
#include <mutex>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "prometheus/collectable.h"
#include "prometheus/counter.h"
#include "prometheus/exposer.h"
#include "prometheus/histogram.h"
#include "prometheus/metric_family.h"
#include "prometheus/registry.h"
#include "prometheus/text_serializer.h"

namespace relayplan::server {

class ServerMetrics::CallbackCollectable final : public prometheus::Collectable {
 public:
  std::vector<prometheus::MetricFamily> Collect() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<prometheus::MetricFamily> families;
    if (solve_) {
      const SolveStats stats = solve_();
      families.push_back(Gauge("relayplan_solves_in_flight", "Solves running now.", stats.in_flight));
      families.push_back(Counter("relayplan_solves_rejected_total",
                                 "Requests refused with RESOURCE_EXHAUSTED because every solve slot was busy.",
                                 stats.rejected));
    }
    if (map_cache_) {
      const MapCacheStats stats = map_cache_();
      families.push_back(Counter("relayplan_map_cache_hits_total", "Map digests found in the map cache.", stats.hits));
      families.push_back(
          Counter("relayplan_map_cache_misses_total", "Map digests not found in the map cache.", stats.misses));
      families.push_back(Counter("relayplan_map_cache_evictions_total", "Grids evicted from the map cache.",
                                 stats.evictions));
      families.push_back(Gauge("relayplan_map_cache_bytes", "Bytes held by the map cache.", stats.bytes));
      families.push_back(Gauge("relayplan_map_cache_entries", "Grids held by the map cache.", stats.entries));
      families.push_back(Gauge("relayplan_map_cache_max_bytes", "The map cache's bound (--cache_bytes).",
                               stats.max_bytes));
    }
    if (field_cache_) {
      const FieldCacheStats stats = field_cache_();
      families.push_back(Counter("relayplan_field_cache_hits_total", "Fields served from the field cache.",
                                 stats.hits));
      families.push_back(Counter("relayplan_field_cache_misses_total", "Fields computed.", stats.misses));
      families.push_back(Gauge("relayplan_field_cache_bytes", "Bytes held by the field cache.", stats.bytes));
    }
    return families;
  }

  std::function<SolveStats()> solve_;
  std::function<MapCacheStats()> map_cache_;
  std::function<FieldCacheStats()> field_cache_;
  mutable std::mutex mutex_;

 private:
  static prometheus::MetricFamily Family(std::string name, std::string help, prometheus::MetricType type,
                                         double value) {
    prometheus::MetricFamily family;
    family.name = std::move(name);
    family.help = std::move(help);
    family.type = type;
    prometheus::ClientMetric metric;
    if (type == prometheus::MetricType::Counter) {
      metric.counter.value = value;
    } else {
      metric.gauge.value = value;
    }
    family.metric.push_back(std::move(metric));
    return family;
  }
  static prometheus::MetricFamily Gauge(std::string name, std::string help, int64_t value) {
    return Family(std::move(name), std::move(help), prometheus::MetricType::Gauge, static_cast<double>(value));
  }
  static prometheus::MetricFamily Counter(std::string name, std::string help, int64_t value) {
    return Family(std::move(name), std::move(help), prometheus::MetricType::Counter, static_cast<double>(value));
  }
};

ServerMetrics::ServerMetrics()
    : registry_(std::make_shared<prometheus::Registry>()), callbacks_(std::make_shared<CallbackCollectable>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("relayplan_rpc_requests_total")
                   .Help("Finished RPCs by method and gRPC status code.")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("relayplan_rpc_latency_seconds")
                  .Help("RPC latency inside the server by method and gRPC status code, seconds.")
                  .Register(*registry_);
}

ServerMetrics::~ServerMetrics() = default;

void ServerMetrics::RecordRpc(std::string_view method, std::string_view code, double seconds) {
  static const prometheus::Histogram::BucketBoundaries kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                                   0.25,  0.5,    1.0,   2.5,  5.0,   10.0, 30.0,
                                                                   60.0};
  const prometheus::Labels labels = {{"method", std::string(method)}, {"code", std::string(code)}};
  requests_->Add(labels).Increment();
  latency_->Add(labels, kBuckets).Observe(seconds);
}

void ServerMetrics::SetSolveStatsSource(std::function<SolveStats()> source) {
  std::lock_guard<std::mutex> lock(callbacks_->mutex_);
  callbacks_->solve_ = std::move(source);
}

void ServerMetrics::SetMapCacheStatsSource(std::function<MapCacheStats()> source) {
  std::lock_guard<std::mutex> lock(callbacks_->mutex_);
  callbacks_->map_cache_ = std::move(source);
}

void ServerMetrics::SetFieldCacheStatsSource(std::function<FieldCacheStats()> source) {
  std::lock_guard<std::mutex> lock(callbacks_->mutex_);
  callbacks_->field_cache_ = std::move(source);
}

absl::StatusOr<int> ServerMetrics::Start(const std::string& address) {
  try {
    exposer_ = std::make_unique<prometheus::Exposer>(address, 2);
  } catch (const std::exception& error) {
    return absl::UnavailableError(absl::StrCat("cannot serve metrics on ", address, ": ", error.what()));
  }
  exposer_->RegisterCollectable(registry_);
  exposer_->RegisterCollectable(callbacks_);
  const std::vector<int> ports = exposer_->GetListeningPorts();
  if (ports.empty()) return absl::UnavailableError(absl::StrCat("metrics server on ", address, " has no port"));
  return ports.front();
}

std::string ServerMetrics::Serialize() const {
  std::vector<prometheus::MetricFamily> families = registry_->Collect();
  for (auto& family : callbacks_->Collect()) families.push_back(std::move(family));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace relayplan::server
