#include "client/relayctl/outputs.h"

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "client/plan_viewer.h"
#include "core/common/status_macros.h"
#include "proto/api/json.h"

namespace relayplan::client {

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += absl::StrFormat("\\u%04x", static_cast<int>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return absl::StrFormat("%.10g", value);
}

absl::Status PrintJson(const google::protobuf::Message& message) {
  absl::StatusOr<std::string> json = api::ToJson(message, /*pretty=*/true);
  if (!json.ok()) return json.status();
  std::cout << *json;
  if (json->empty() || json->back() != '\n') std::cout << "\n";
  return absl::OkStatus();
}

absl::Status WritePictures(const CliFlags& flags, const LoadedMap& map, const std::function<void(Scene&)>& draw) {
  if (!flags.Has("svg") && !flags.Has("png")) return absl::OkStatus();
  auto scene = MapScene(map.map_ref.grid(), map.unknown_is_free);
  if (!scene.ok()) return scene.status();
  scene->map_name = map.source;
  draw(*scene);
  if (flags.Has("svg")) {
    if (absl::Status status = WriteSvg(*scene, *flags.String("svg")); !status.ok()) return status;
  }
  if (flags.Has("png")) {
    if (absl::Status status = WritePng(*scene, *flags.String("png")); !status.ok()) return status;
  }
  return absl::OkStatus();
}

absl::Status WriteViewer(const CliFlags& flags, const LoadedMap& map, const relayplan::v1::RelayTree& tree,
                         const relayplan::v1::Plan& plan) {
  if (!flags.Has("html")) return absl::OkStatus();
  return WritePlanViewer(map.map_ref.grid(), tree, plan, *flags.String("html"));
}

absl::Status WritePlanFiles(const CliFlags& flags, const LoadedMap& map, const relayplan::v1::RelayTree& tree,
                            const relayplan::v1::Plan& plan) {
  RELAYPLAN_RETURN_IF_ERROR(WritePictures(flags, map, [&](Scene& scene) { AddPlan(scene, plan, &tree); }));
  return WriteViewer(flags, map, tree, plan);
}

absl::Status PrintResponse(const CliFlags& flags, const google::protobuf::Message& response,
                           const std::string& summary) {
  if (flags.Bool("json")) return PrintJson(response);
  std::cout << summary;
  PrintPictureNote(flags);
  return absl::OkStatus();
}

void PrintPictureNote(const CliFlags& flags) {
  if (flags.Bool("json")) return;
  for (const char* kind : {"svg", "png", "html"}) {
    if (flags.Has(kind)) std::cout << "wrote " << *flags.String(kind) << "\n";
  }
}

}  // namespace relayplan::client
