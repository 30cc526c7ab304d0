#include "proto/status_details.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "google/protobuf/any.pb.h"

namespace relayplan {
namespace {

// The ErrorInfo reason of a status without one: the code's name (absl's),
// except for the two reasons the API spells its own way.
std::string DefaultReason(absl::StatusCode code) {
  if (code == absl::StatusCode::kInvalidArgument) return std::string(error_reason::kInvalidArgument);
  if (code == absl::StatusCode::kUnimplemented) return std::string(error_reason::kNotImplemented);
  return absl::StatusCodeToString(code);
}

}  // namespace

std::string DetailTypeUrl(const google::protobuf::Descriptor& descriptor) {
  return absl::StrCat("type.googleapis.com/", descriptor.full_name());
}

void AttachDetail(absl::Status& status, const google::protobuf::Message& detail) {
  if (status.ok()) return;
  status.SetPayload(DetailTypeUrl(*detail.GetDescriptor()), absl::Cord(detail.SerializeAsString()));
}

absl::Status ErrorWithInfo(absl::StatusCode code, std::string_view message, std::string_view reason,
                           const std::vector<std::pair<std::string, std::string>>& metadata) {
  absl::Status status(code, absl::string_view(message.data(), message.size()));
  google::rpc::ErrorInfo info;
  info.set_reason(std::string(reason));
  info.set_domain(std::string(kErrorDomain));
  for (const auto& [key, value] : metadata) (*info.mutable_metadata())[key] = value;
  AttachDetail(status, info);
  return status;
}

void AttachRetryInfo(absl::Status& status, std::chrono::milliseconds delay) {
  google::rpc::RetryInfo retry;
  retry.mutable_retry_delay()->set_seconds(delay.count() / 1000);
  retry.mutable_retry_delay()->set_nanos(static_cast<int32_t>((delay.count() % 1000) * 1000000));
  AttachDetail(status, retry);
}

google::rpc::Status ToRpcStatus(const absl::Status& status) {
  google::rpc::Status wire;
  wire.set_code(static_cast<int32_t>(status.code()));
  wire.set_message(std::string(status.message()));
  if (status.ok()) return wire;
  // absl visits payloads in an unspecified (address-dependent) order; clients and logs get them sorted by type URL.
  std::vector<std::pair<std::string, std::string>> details;
  status.ForEachPayload([&](absl::string_view type_url, const absl::Cord& payload) {
    std::string bytes;
    absl::CopyCordToString(payload, &bytes);
    details.emplace_back(std::string(type_url), std::move(bytes));
  });
  const std::string error_info_url = DetailTypeUrl(*google::rpc::ErrorInfo::descriptor());
  const bool has_error_info = std::any_of(details.begin(), details.end(),
                                          [&](const auto& detail) { return detail.first == error_info_url; });
  if (!has_error_info) {
    google::rpc::ErrorInfo info;
    info.set_reason(std::string(DefaultReason(status.code())));
    info.set_domain(std::string(kErrorDomain));
    details.emplace_back(error_info_url, info.SerializeAsString());
  }
  std::sort(details.begin(), details.end());
  for (auto& [type_url, bytes] : details) {
    google::protobuf::Any* any = wire.add_details();
    any->set_type_url(std::move(type_url));
    any->set_value(std::move(bytes));
  }
  return wire;
}

absl::Status FromRpcStatus(const google::rpc::Status& wire) {
  absl::Status status(static_cast<absl::StatusCode>(wire.code()), wire.message());
  if (status.ok()) return status;
  for (const auto& any : wire.details()) status.SetPayload(any.type_url(), absl::Cord(any.value()));
  return status;
}

std::optional<google::rpc::Status> ParseRpcStatus(std::string_view bytes) {
  google::rpc::Status wire;
  if (!wire.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) return std::nullopt;
  return wire;
}

}  // namespace relayplan
