// What relayctl's subcommands print and write, shared by all of them: the
// response JSON (protobuf's JSON mapping, proto/api/json.h), JSON scalars for
// the hand-built objects, and the --svg / --png / --html files.
//
// Thread safety: free functions; they write to std::cout or to files.
#ifndef RELAYPLAN_CLIENT_RELAYCTL_OUTPUTS_H_
#define RELAYPLAN_CLIENT_RELAYCTL_OUTPUTS_H_

#include <functional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "client/cli_flags.h"
#include "client/cli_inputs.h"
#include "client/picture.h"
#include "google/protobuf/message.h"
#include "relayplan/v1/plan.pb.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::client {

// `text` as a JSON string literal (quotes included).
[[nodiscard]] std::string JsonString(std::string_view text);
// %.10g, or null when not finite.
[[nodiscard]] std::string JsonNumber(double value);

// The message in pretty JSON on std::cout, ending with a newline.
[[nodiscard]] absl::Status PrintJson(const google::protobuf::Message& message);

// --svg FILE and --png FILE (either, both or neither): the map with what
// `draw` adds. Errors are those of client/picture.h.
[[nodiscard]] absl::Status WritePictures(const CliFlags& flags, const LoadedMap& map,
                                         const std::function<void(Scene&)>& draw);

// --html FILE: the plan viewer page (client/plan_viewer.h).
[[nodiscard]] absl::Status WriteViewer(const CliFlags& flags, const LoadedMap& map,
                                       const relayplan::v1::RelayTree& tree, const relayplan::v1::Plan& plan);

// allocate and plan: --svg / --png (the plan over its tree) and --html.
[[nodiscard]] absl::Status WritePlanFiles(const CliFlags& flags, const LoadedMap& map,
                                          const relayplan::v1::RelayTree& tree, const relayplan::v1::Plan& plan);

// The response: with --json its JSON, otherwise `summary` and the "wrote
// FILE" lines.
[[nodiscard]] absl::Status PrintResponse(const CliFlags& flags, const google::protobuf::Message& response,
                                         const std::string& summary);

// "wrote FILE" for each of --svg, --png and --html given (not with --json).
void PrintPictureNote(const CliFlags& flags);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_RELAYCTL_OUTPUTS_H_
