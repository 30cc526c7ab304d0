// libFuzzer target: MovingAI .map text (ParseMovingAiMapText).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/grid/map_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<relayplan::OccupancyMessage> message =
      relayplan::ParseMovingAiMapText(text, "fuzz.map", 0.2);
  if (!message.ok()) {
    if (message.status().code() != absl::StatusCode::kInvalidArgument) std::abort();
    return 0;
  }
  if (message->data.size() != static_cast<size_t>(message->width) * message->height) std::abort();
  for (const int8_t value : message->data) {
    if (value != 0 && value != 100) std::abort();
  }
  return 0;
}
