#include "core/grid/occupancy_grid.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/grid/grid_digest.h"

namespace relayplan {

std::string GridDigest(const OccupancyMessage& message) {
  return GridDigestOf(GridDigestInput{
      static_cast<uint32_t>(message.width), static_cast<uint32_t>(message.height), message.resolution,
      message.origin.x, message.origin.y, message.origin.yaw,
      std::string_view(reinterpret_cast<const char*>(message.data.data()), message.data.size())});
}

absl::StatusOr<OccupancyGrid> OccupancyGrid::Create(OccupancyMessage message, BlockingRule rule) {
  RELAYPLAN_RETURN_IF_ERROR(Check(message));
  std::string digest = GridDigest(message);
  return OccupancyGrid(std::make_shared<const OccupancyMessage>(std::move(message)), rule,
                       std::make_shared<const std::string>(std::move(digest)));
}

absl::StatusOr<OccupancyGrid> OccupancyGrid::CreateWithDigest(OccupancyMessage message, std::string digest,
                                                              BlockingRule rule) {
  RELAYPLAN_RETURN_IF_ERROR(Check(message));
  return OccupancyGrid(std::make_shared<const OccupancyMessage>(std::move(message)), rule,
                       std::make_shared<const std::string>(std::move(digest)));
}

absl::Status OccupancyGrid::Check(const OccupancyMessage& message) {
  if (message.width < 1 || message.height < 1) {
    return absl::InvalidArgumentError(absl::StrCat("width and height must be at least 1, got ",
                                                   message.width, " x ", message.height));
  }
  const int64_t cells = int64_t{message.width} * message.height;
  if (cells > kMaxGridCells) {
    return absl::InvalidArgumentError(absl::StrCat("width x height = ", cells,
                                                   " cells exceeds the limit of ", kMaxGridCells));
  }
  if (static_cast<int64_t>(message.data.size()) != cells) {
    return absl::InvalidArgumentError(absl::StrCat("data has ", message.data.size(),
                                                   " values, width x height is ", cells));
  }
  if (!std::isfinite(message.resolution) || message.resolution <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("resolution must be a positive finite number of metres, got ", message.resolution));
  }
  if (!std::isfinite(message.origin.x) || !std::isfinite(message.origin.y) ||
      !std::isfinite(message.origin.yaw)) {
    return absl::InvalidArgumentError("origin x, y and yaw must be finite");
  }
  for (size_t i = 0; i < message.data.size(); ++i) {
    const int8_t v = message.data[i];
    if (v < -1 || v > 100) {
      return absl::InvalidArgumentError(
          absl::StrCat("data[", i, "] = ", static_cast<int>(v), " is outside -1 and 0..100"));
    }
  }
  return absl::OkStatus();
}

OccupancyGrid::OccupancyGrid(std::shared_ptr<const OccupancyMessage> message, BlockingRule rule,
                             std::shared_ptr<const std::string> digest)
    : message_(std::move(message)), rule_(rule), digest_(std::move(digest)) {
  const auto& data = message_->data;
  blocked_.resize(data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    const int8_t v = data[i];
    bool blocked;
    if (v < 0) {
      ++unknown_cells_;
      blocked = rule_ == BlockingRule::kUnknownIsBlocked;
    } else {
      blocked = v >= kOccupiedThreshold;
      if (blocked) ++blocked_cells_;
    }
    blocked_[i] = blocked ? 1 : 0;
    if (!blocked) ++free_cells_;
  }
  cos_yaw_ = std::cos(message_->origin.yaw);
  sin_yaw_ = std::sin(message_->origin.yaw);
}

OccupancyGrid OccupancyGrid::WithBlockingRule(BlockingRule rule) const {
  return OccupancyGrid(message_, rule, digest_);
}

std::optional<Cell> OccupancyGrid::WorldToCell(const Point2& world) const {
  if (!IsFinite(world)) return std::nullopt;
  const double dx = world.x - origin().x;
  const double dy = world.y - origin().y;
  // Inverse rotation into the grid frame.
  const double gx = cos_yaw_ * dx + sin_yaw_ * dy;
  const double gy = -sin_yaw_ * dx + cos_yaw_ * dy;
  const double fx = std::floor(gx / resolution());
  const double fy = std::floor(gy / resolution());
  if (fx < 0 || fy < 0 || fx >= width() || fy >= height()) return std::nullopt;
  return Cell{static_cast<int>(fx), static_cast<int>(fy)};
}

Point2 OccupancyGrid::CellCentre(const Cell& cell) const {
  const double gx = (cell.x + 0.5) * resolution();
  const double gy = (cell.y + 0.5) * resolution();
  return Point2{origin().x + cos_yaw_ * gx - sin_yaw_ * gy, origin().y + sin_yaw_ * gx + cos_yaw_ * gy};
}

}  // namespace relayplan
