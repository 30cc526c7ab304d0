#include "client/vda5050_out.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "proto/api/json.h"

namespace relayplan::client {
namespace {

bool SafeFileName(const std::string& name) {
  if (name.empty() || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

absl::Status WriteVda5050Orders(const std::string& directory, const relayplan::v1::PlanDeploymentResponse& response) {
  if (response.vda5050_orders().empty()) {
    return absl::InvalidArgumentError("--vda5050-out: the plan has no robot with tasks, so no order to write");
  }
  for (const relayplan::v1::Vda5050Order& order : response.vda5050_orders()) {
    if (!SafeFileName(order.robot_id())) {
      return absl::InvalidArgumentError(absl::StrCat("--vda5050-out: robot id \"", order.robot_id(),
                                                     "\" is not a safe file name ([A-Za-z0-9._-])"));
    }
  }
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return absl::UnavailableError(absl::StrCat("--vda5050-out: ", directory, ": ", error.message()));
  for (const relayplan::v1::Vda5050Order& order : response.vda5050_orders()) {
    absl::StatusOr<std::string> json = api::ToJson(order.order());
    if (!json.ok()) return json.status();
    const std::string path = (std::filesystem::path(directory) / (order.robot_id() + ".json")).string();
    std::ofstream out(path);
    out << *json << "\n";
    if (!out.good()) return absl::UnavailableError(absl::StrCat("--vda5050-out: cannot write ", path));
  }
  return absl::OkStatus();
}

}  // namespace relayplan::client
