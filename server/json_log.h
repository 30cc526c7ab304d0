// Structured logs: one JSON object per line with --log_json (spdlog pattern
// {"ts":…,"level":…,"pid":…,"msg":{…}}), or "event key=value …" text
// otherwise. spdlog does not escape, so every string value goes through
// JsonEscape (request ids, peers and map names come from the network).
//
// Thread safety: LogEvent is a plain value; ConfigureLogging must be called
// once before other threads log.
#ifndef RELAYPLAN_SERVER_JSON_LOG_H_
#define RELAYPLAN_SERVER_JSON_LOG_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace relayplan::server {

// `text` as a JSON string literal, quotes included: '"' and '\\' escaped,
// control characters as \n, \t, … or \u00XX, bytes that are not valid UTF-8
// replaced by \ufffd, so the line is always valid JSON (core/common/
// json_string.h with sanitise_utf8).
[[nodiscard]] std::string JsonEscape(std::string_view text);

// Sets spdlog's default logger pattern; `json` selects JSON lines.
void ConfigureLogging(bool json);
[[nodiscard]] bool LoggingIsJson();

// One log event: LogEvent("rpc").Add("method", m).Add("ms", 1.5).Info();
class LogEvent {
 public:
  explicit LogEvent(std::string_view event);
  LogEvent& Add(std::string_view key, std::string_view value);
  LogEvent& Add(std::string_view key, const char* value) { return Add(key, std::string_view(value)); }
  LogEvent& Add(std::string_view key, const std::string& value) { return Add(key, std::string_view(value)); }
  LogEvent& Add(std::string_view key, int64_t value);
  LogEvent& Add(std::string_view key, int value) { return Add(key, static_cast<int64_t>(value)); }
  LogEvent& Add(std::string_view key, double value);
  LogEvent& Add(std::string_view key, bool value);

  // The rendered message (a JSON object, or text).
  [[nodiscard]] std::string Render() const;
  void Info() const;
  void Warn() const;
  void Error() const;

 private:
  void AddRaw(std::string_view key, std::string_view json_value, std::string_view text_value);
  bool json_;
  std::string body_;
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_JSON_LOG_H_
