// JSON printing and parsing of API messages in protobuf's JSON mapping, as
// DESIGN.md's CLI contract wants it: proto field names preserved, fields with
// default values printed (counts are int32, so they print as numbers).
//
// Thread safety: free functions.
#ifndef RELAYPLAN_PROTO_API_JSON_H_
#define RELAYPLAN_PROTO_API_JSON_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "google/protobuf/message.h"

namespace relayplan::api {

// `message` as JSON; `pretty` adds newlines and indentation. Internal on a
// printer failure (e.g. an enum value the schema does not know).
[[nodiscard]] absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message, bool pretty = true);

// Parses JSON into `message` (cleared first). Accepts proto and lowerCamel
// field names; unknown fields are an InvalidArgument naming the problem.
[[nodiscard]] absl::Status FromJson(std::string_view json, google::protobuf::Message& message);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_JSON_H_
