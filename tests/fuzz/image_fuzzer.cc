// libFuzzer target: PGM (P5/P2) and PNG bytes through OccupancyFromImageBytes,
// under each of map_server's modes (the first byte picks mode and negate).
// A result must be a valid occupancy message of the declared size; an error
// must be InvalidArgument (or ResourceExhausted when memory runs out). The
// run's -rss_limit_mb / -malloc_limit_mb make an allocation of the declared
// size out of a small input fail the run (PNG bombs, issue 15 fault 7).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/grid/map_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  relayplan::RosMapMetadata metadata;
  metadata.resolution = 0.05;
  metadata.mode = static_cast<relayplan::MapMode>(data[0] % 3);
  metadata.negate = (data[0] & 0x4) != 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  const absl::StatusOr<relayplan::OccupancyMessage> message =
      relayplan::OccupancyFromImageBytes(bytes, metadata, "fuzz.img");
  if (!message.ok()) {
    const absl::StatusCode code = message.status().code();
    if (code != absl::StatusCode::kInvalidArgument && code != absl::StatusCode::kResourceExhausted) std::abort();
    return 0;
  }
  if (message->width < 1 || message->height < 1 ||
      message->data.size() != static_cast<size_t>(message->width) * message->height) {
    std::abort();
  }
  for (const int8_t value : message->data) {
    if (value < -1 || value > 100) std::abort();
  }
  return 0;
}
