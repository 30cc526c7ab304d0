#include "server/json_log.h"

#include <atomic>
#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "core/common/json_string.h"
#include "spdlog/sinks/stdout_sinks.h"
#include "spdlog/spdlog.h"

namespace relayplan::server {
namespace {

std::atomic<bool> g_json{false};

}  // namespace

std::string JsonEscape(std::string_view text) { return JsonString(text, JsonStringOptions{.sanitise_utf8 = true}); }

void ConfigureLogging(bool json) {
  g_json.store(json);
  // Logs go to stderr, uncoloured (colour codes would break JSON lines).
  if (spdlog::get("relayplan") == nullptr) spdlog::set_default_logger(spdlog::stderr_logger_mt("relayplan"));
  if (json) {
    spdlog::set_pattern(R"({"ts":"%Y-%m-%dT%H:%M:%S.%fZ","level":"%l","pid":%P,"msg":%v})",
                        spdlog::pattern_time_type::utc);
  } else {
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%fZ %l %v", spdlog::pattern_time_type::utc);
  }
}

bool LoggingIsJson() { return g_json.load(); }

LogEvent::LogEvent(std::string_view event) : json_(LoggingIsJson()) {
  if (json_) {
    body_ = absl::StrCat("{\"event\":", JsonEscape(event));
  } else {
    body_ = std::string(event);
  }
}

void LogEvent::AddRaw(std::string_view key, std::string_view json_value, std::string_view text_value) {
  if (json_) {
    absl::StrAppend(&body_, ",", JsonEscape(key), ":", absl::string_view(json_value.data(), json_value.size()));
  } else {
    absl::StrAppend(&body_, " ", absl::string_view(key.data(), key.size()), "=",
                    absl::string_view(text_value.data(), text_value.size()));
  }
}

LogEvent& LogEvent::Add(std::string_view key, std::string_view value) {
  const std::string escaped = JsonEscape(value);
  // Text mode quotes the value too, so that a value cannot forge a field.
  AddRaw(key, escaped, escaped);
  return *this;
}

LogEvent& LogEvent::Add(std::string_view key, int64_t value) {
  const std::string text = absl::StrCat(value);
  AddRaw(key, text, text);
  return *this;
}

LogEvent& LogEvent::Add(std::string_view key, double value) {
  // JSON has no NaN or infinity.
  const std::string text = std::isfinite(value) ? absl::StrCat(value) : std::string("null");
  AddRaw(key, text, text);
  return *this;
}

LogEvent& LogEvent::Add(std::string_view key, bool value) {
  AddRaw(key, value ? "true" : "false", value ? "true" : "false");
  return *this;
}

std::string LogEvent::Render() const { return json_ ? body_ + "}" : body_; }

void LogEvent::Info() const { spdlog::info("{}", Render()); }
void LogEvent::Warn() const { spdlog::warn("{}", Render()); }
void LogEvent::Error() const { spdlog::error("{}", Render()); }

}  // namespace relayplan::server
