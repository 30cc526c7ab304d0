#include "server/json_log.h"

#include <atomic>
#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "spdlog/sinks/stdout_sinks.h"
#include "spdlog/spdlog.h"

namespace relayplan::server {
namespace {

std::atomic<bool> g_json{false};

// Length of the valid UTF-8 sequence at s[i], or 0.
size_t Utf8SequenceLength(std::string_view s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  size_t length;
  uint32_t code;
  if (c < 0x80) return 1;
  if ((c & 0xe0) == 0xc0) {
    length = 2;
    code = c & 0x1f;
  } else if ((c & 0xf0) == 0xe0) {
    length = 3;
    code = c & 0x0f;
  } else if ((c & 0xf8) == 0xf0) {
    length = 4;
    code = c & 0x07;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3f);
  }
  // Overlong forms, surrogates and values above U+10FFFF are invalid.
  static constexpr uint32_t kMinimum[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kMinimum[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return length;
}

}  // namespace

std::string JsonEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out.push_back('"');
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    switch (c) {
      case '"': out += "\\\""; ++i; continue;
      case '\\': out += "\\\\"; ++i; continue;
      case '\b': out += "\\b"; ++i; continue;
      case '\f': out += "\\f"; ++i; continue;
      case '\n': out += "\\n"; ++i; continue;
      case '\r': out += "\\r"; ++i; continue;
      case '\t': out += "\\t"; ++i; continue;
      default: break;
    }
    if (c < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
      out += buffer;
      ++i;
      continue;
    }
    const size_t length = Utf8SequenceLength(text, i);
    if (length == 0) {
      out += "\\ufffd";
      ++i;
      continue;
    }
    out.append(text.substr(i, length));
    i += length;
  }
  out.push_back('"');
  return out;
}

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
