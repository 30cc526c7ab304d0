#include "proto/message_json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "core/common/json_string.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"
#include "relayplan/v1/grid.pb.h"

namespace relayplan {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Strings as protobuf's JSON printer writes them (< and > escaped too).
void AppendString(std::string_view text, std::string& out) {
  AppendJsonString(text, out, JsonStringOptions{.escape_angle_brackets = true});
}

template <typename Float>
void AppendFloat(Float value, std::string& out) {
  if (std::isnan(value)) {
    out += "\"NaN\"";
  } else if (std::isinf(value)) {
    out += value > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  } else {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
  }
}

void AppendValue(const Message& message, const Reflection& reflection, const FieldDescriptor& field, int index,
                 std::string& out);

void AppendDuration(const Message& message, std::string& out) {
  const google::protobuf::Descriptor& d = *message.GetDescriptor();
  const Reflection& r = *message.GetReflection();
  const int64_t seconds = r.GetInt64(message, d.FindFieldByName("seconds"));
  const int32_t nanos = r.GetInt32(message, d.FindFieldByName("nanos"));
  std::string text = absl::StrCat(seconds < 0 || nanos < 0 ? "-" : "", std::llabs(seconds));
  const int32_t fraction = std::abs(nanos);
  char digits[16] = "";
  if (fraction % 1000000 == 0 && fraction != 0) {
    std::snprintf(digits, sizeof digits, ".%03d", fraction / 1000000);
  } else if (fraction % 1000 == 0 && fraction != 0) {
    std::snprintf(digits, sizeof digits, ".%06d", fraction / 1000);
  } else if (fraction != 0) {
    std::snprintf(digits, sizeof digits, ".%09d", fraction);
  }
  text += digits;
  AppendString(text + "s", out);
}

void AppendMessage(const Message& message, std::string& out) {
  // Path points are most of a plan's bytes: printed without reflection (the
  // same text the walk below writes for them).
  if (const auto* point = dynamic_cast<const relayplan::v1::Point2*>(&message); point != nullptr) {
    out += "{\"x\":";
    AppendFloat(point->x(), out);
    out += ",\"y\":";
    AppendFloat(point->y(), out);
    out.push_back('}');
    return;
  }
  const google::protobuf::Descriptor& descriptor = *message.GetDescriptor();
  if (descriptor.file()->name().rfind("google/protobuf/", 0) == 0) {
    if (descriptor.full_name() == "google.protobuf.Duration") {
      AppendDuration(message, out);
      return;
    }
    std::string json;
    google::protobuf::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    options.always_print_primitive_fields = true;
    (void)google::protobuf::util::MessageToJsonString(message, &json, options);
    out += json.empty() ? "null" : json;
    return;
  }
  const Reflection& reflection = *message.GetReflection();
  out.push_back('{');
  bool first = true;
  for (int i = 0; i < descriptor.field_count(); ++i) {
    const FieldDescriptor& field = *descriptor.field(i);
    const bool repeated = field.is_repeated();
    if (!repeated) {
      const bool in_oneof = field.containing_oneof() != nullptr;
      const bool is_message = field.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE;
      if ((in_oneof || is_message || field.has_presence()) && !reflection.HasField(message, &field)) continue;
    }
    if (!first) out.push_back(',');
    first = false;
    out.push_back('"');  // field names are identifiers: nothing to escape
    out += field.name();
    out += "\":";
    if (field.is_map()) {
      out.push_back('{');
      const int size = reflection.FieldSize(message, &field);
      for (int k = 0; k < size; ++k) {
        const Message& entry = reflection.GetRepeatedMessage(message, &field, k);
        const Reflection& entry_reflection = *entry.GetReflection();
        const FieldDescriptor& key = *entry.GetDescriptor()->map_key();
        const FieldDescriptor& value = *entry.GetDescriptor()->map_value();
        if (k > 0) out.push_back(',');
        std::string key_text;
        AppendValue(entry, entry_reflection, key, -1, key_text);
        if (key_text.empty() || key_text.front() != '"') key_text = absl::StrCat("\"", key_text, "\"");
        out += key_text;
        out.push_back(':');
        AppendValue(entry, entry_reflection, value, -1, out);
      }
      out.push_back('}');
    } else if (repeated) {
      out.push_back('[');
      const int size = reflection.FieldSize(message, &field);
      for (int k = 0; k < size; ++k) {
        if (k > 0) out.push_back(',');
        AppendValue(message, reflection, field, k, out);
      }
      out.push_back(']');
    } else {
      AppendValue(message, reflection, field, -1, out);
    }
  }
  out.push_back('}');
}

// `index` < 0: the singular field.
void AppendValue(const Message& message, const Reflection& reflection, const FieldDescriptor& field, int index,
                 std::string& out) {
  const bool one = index < 0;
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32: {
      char buffer[16];
      const int32_t value = one ? reflection.GetInt32(message, &field) : reflection.GetRepeatedInt32(message, &field, index);
      out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
      break;
    }
    case FieldDescriptor::CPPTYPE_UINT32:
      out += absl::StrCat(one ? reflection.GetUInt32(message, &field)
                              : reflection.GetRepeatedUInt32(message, &field, index));
      break;
    case FieldDescriptor::CPPTYPE_INT64:
      AppendString(absl::StrCat(one ? reflection.GetInt64(message, &field)
                                    : reflection.GetRepeatedInt64(message, &field, index)),
                   out);
      break;
    case FieldDescriptor::CPPTYPE_UINT64:
      AppendString(absl::StrCat(one ? reflection.GetUInt64(message, &field)
                                    : reflection.GetRepeatedUInt64(message, &field, index)),
                   out);
      break;
    case FieldDescriptor::CPPTYPE_DOUBLE:
      AppendFloat(one ? reflection.GetDouble(message, &field) : reflection.GetRepeatedDouble(message, &field, index),
                  out);
      break;
    case FieldDescriptor::CPPTYPE_FLOAT:
      AppendFloat(one ? reflection.GetFloat(message, &field) : reflection.GetRepeatedFloat(message, &field, index),
                  out);
      break;
    case FieldDescriptor::CPPTYPE_BOOL:
      out += (one ? reflection.GetBool(message, &field) : reflection.GetRepeatedBool(message, &field, index))
                 ? "true"
                 : "false";
      break;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const int number =
          one ? reflection.GetEnumValue(message, &field) : reflection.GetRepeatedEnumValue(message, &field, index);
      const google::protobuf::EnumValueDescriptor* value = field.enum_type()->FindValueByNumber(number);
      if (value != nullptr) {
        AppendString(value->name(), out);
      } else {
        out += absl::StrCat(number);
      }
      break;
    }
    case FieldDescriptor::CPPTYPE_STRING: {
      std::string scratch;
      const std::string& text = one ? reflection.GetStringReference(message, &field, &scratch)
                                    : reflection.GetRepeatedStringReference(message, &field, index, &scratch);
      if (field.type() == FieldDescriptor::TYPE_BYTES) {
        AppendString(absl::Base64Escape(text), out);
      } else {
        AppendString(text, out);
      }
      break;
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      AppendMessage(one ? reflection.GetMessage(message, &field) : reflection.GetRepeatedMessage(message, &field, index),
                    out);
      break;
  }
}

}  // namespace

void AppendMessageJson(const Message& message, std::string& out) {
  out.reserve(out.size() + 3 * message.ByteSizeLong() + 64);  // JSON of a plan is ~2.5x its wire bytes
  AppendMessage(message, out);
}

}  // namespace relayplan
