// Prometheus metrics of the server (prometheus-cpp, pulled over HTTP from
// --metrics_listen at /metrics):
//
//   relayplan_rpc_requests_total{method, code}          counter
//   relayplan_rpc_latency_seconds{method, code}         histogram (1 ms .. 60 s)
//   relayplan_solves_in_flight                          gauge   (callback)
//   relayplan_solves_rejected_total                     counter (callback)
//   relayplan_map_cache_{hits,misses,evictions}_total   counter (callback)
//   relayplan_map_cache_{bytes,entries,max_bytes}       gauge   (callback)
//   relayplan_field_cache_{hits,misses}_total, _bytes   (callback, when set)
//
// The callback metrics are read at scrape time from the sources given with
// Set*Source, so no component needs to push into the registry.
//
// Thread safety: RecordRpc and the scrape are thread-safe; set the sources
// before Start.
#ifndef RELAYPLAN_SERVER_SERVER_METRICS_H_
#define RELAYPLAN_SERVER_SERVER_METRICS_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "server/map_cache.h"

namespace prometheus {
class Exposer;
class Registry;
template <typename T>
class Family;
class Counter;
class Histogram;
}  // namespace prometheus

namespace relayplan::server {

struct SolveStats {
  int64_t in_flight = 0;
  int64_t rejected = 0;
};

// For the field cache of core/fmm once the server holds one.
struct FieldCacheStats {
  int64_t hits = 0;
  int64_t misses = 0;
  int64_t bytes = 0;
};

class ServerMetrics {
 public:
  ServerMetrics();
  ~ServerMetrics();
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // One finished call: `method` is the RPC name, `code` the gRPC code name
  // ("OK", "INVALID_ARGUMENT", ...).
  void RecordRpc(std::string_view method, std::string_view code, double seconds);

  void SetSolveStatsSource(std::function<SolveStats()> source);
  void SetMapCacheStatsSource(std::function<MapCacheStats()> source);
  void SetFieldCacheStatsSource(std::function<FieldCacheStats()> source);

  // Serves /metrics on `address` (HOST:PORT; port 0 picks a free one) and
  // returns the bound port. Unavailable when it cannot bind.
  [[nodiscard]] absl::StatusOr<int> Start(const std::string& address);

  // The text exposition format of every metric (what /metrics serves).
  [[nodiscard]] std::string Serialize() const;

 private:
  class CallbackCollectable;
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<CallbackCollectable> callbacks_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  std::unique_ptr<prometheus::Exposer> exposer_;
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_SERVER_METRICS_H_
