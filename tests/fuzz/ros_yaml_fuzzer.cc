// libFuzzer target: ROS map_server YAML text (ParseRosMapYamlText). Any input
// must give a value or InvalidArgument naming the file, never a crash, a hang
// or an exception.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/grid/map_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<relayplan::RosMapMetadata> metadata = relayplan::ParseRosMapYamlText(text, "fuzz.yaml");
  if (!metadata.ok() && metadata.status().code() != absl::StatusCode::kInvalidArgument &&
      metadata.status().code() != absl::StatusCode::kResourceExhausted) {
    std::abort();
  }
  if (metadata.ok() && !(metadata->resolution > 0.0 && metadata->free_thresh < metadata->occupied_thresh)) {
    std::abort();
  }
  return 0;
}
