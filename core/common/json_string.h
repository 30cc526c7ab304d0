// JSON string literals, the one implementation: proto/message_json.cc (the
// wire's JSON mapping), server/json_log.cc (log lines) and core/vda5050
// (orders) all quote text with it.
//
// Always escaped: " and \ by a backslash, \b \f \n \r \t by name, the other
// bytes below 0x20 as \u00XX. The rest passes through unless an option says
// otherwise.
//
// relayplan::json_string depends on nothing but the standard library; it is
// installed in the export set both the core and the client component load
// (cmake/RelayplanInstall.cmake).
//
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_COMMON_JSON_STRING_H_
#define RELAYPLAN_CORE_COMMON_JSON_STRING_H_

#include <string>
#include <string_view>

namespace relayplan {

struct JsonStringOptions {
  // < and > as \u003c and \u003e, as protobuf's JSON printer writes them (so
  // proto/message_json.h prints the same text).
  bool escape_angle_brackets = false;
  // For text from the network: DEL as \u007f, and each byte that is not part
  // of a well-formed UTF-8 sequence (overlong forms, surrogates and values
  // above U+10FFFF included) as \ufffd, so that the result is valid JSON
  // whatever the input.
  bool sanitise_utf8 = false;
};

// Appends `text` as a JSON string literal, quotes included.
void AppendJsonString(std::string_view text, std::string& out, const JsonStringOptions& options = {});

// `text` as a JSON string literal, quotes included.
[[nodiscard]] std::string JsonString(std::string_view text, const JsonStringOptions& options = {});

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_JSON_STRING_H_
