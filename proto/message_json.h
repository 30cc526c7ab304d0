// MessageToJsonFast: a protobuf message in protobuf's JSON mapping, the way
// relayplan prints it (proto field names, scalar fields with default values
// printed, enums by name, 64-bit integers as strings, bytes as base64,
// NaN / Infinity as strings), written by one reflection walk over the message.
//
// Why: protobuf 3.21's util::MessageToJsonString serialises the message and
// re-reads it through its type resolver; on a default-scenario plan (1.3 MB
// of JSON) that took ~1.3 s on this machine, against tens of milliseconds for
// this walk. The output parses back to the same message with
// util::JsonStringToMessage (tests/unit/api/message_json_test.cc).
// Doubles are printed in their shortest round-trip form (std::to_chars).
// google.protobuf.Duration prints as "1.500s"; Any and the other well-known
// types fall back to util::MessageToJsonString for that sub-message.
//
// Thread safety: free function; reads `message` only.
#ifndef RELAYPLAN_PROTO_MESSAGE_JSON_H_
#define RELAYPLAN_PROTO_MESSAGE_JSON_H_

#include <string>

#include "google/protobuf/message.h"

namespace relayplan {

// Appends the JSON of `message` to `out`.
void AppendMessageJson(const google::protobuf::Message& message, std::string& out);

[[nodiscard]] inline std::string MessageToJsonFast(const google::protobuf::Message& message) {
  std::string out;
  AppendMessageJson(message, out);
  return out;
}

}  // namespace relayplan

#endif  // RELAYPLAN_PROTO_MESSAGE_JSON_H_
