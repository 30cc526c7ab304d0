#include "client/cli_flags.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace relayplan::client {

absl::StatusOr<CliFlags> CliFlags::Parse(const std::vector<std::string>& args, const std::set<std::string>& allowed,
                                         const std::set<std::string>& boolean, const std::string& command) {
  CliFlags flags;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(command, ": unexpected argument '", arg, "' (flags start with --; see ", command, " --help)"));
    }
    std::string name = arg.substr(2);
    std::optional<std::string> value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name.resize(eq);
    }
    if (allowed.count(name) == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(command, ": unknown flag --", name, " (", command, " --help lists the flags)"));
    }
    if (flags.values_.count(name) > 0) {
      return absl::InvalidArgumentError(absl::StrCat(command, ": --", name, " is given twice"));
    }
    if (boolean.count(name) > 0) {
      if (value.has_value() && *value != "true" && *value != "false" && *value != "1" && *value != "0") {
        return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected true or false, got '", *value, "'"));
      }
      flags.values_[name] = value.value_or("true");
      continue;
    }
    if (!value.has_value()) {
      if (i + 1 >= args.size()) return absl::InvalidArgumentError(absl::StrCat("--", name, ": missing value"));
      value = args[++i];
    }
    flags.values_[name] = *value;
  }
  return flags;
}

bool CliFlags::Bool(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() && (it->second == "true" || it->second == "1");
}

std::optional<std::string> CliFlags::String(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

absl::StatusOr<std::optional<double>> CliFlags::Double(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::optional<double>();
  double value = 0.0;
  if (!absl::SimpleAtod(it->second, &value) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected a finite number, got '", it->second, "'"));
  }
  return std::optional<double>(value);
}

absl::StatusOr<std::optional<int64_t>> CliFlags::Int(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::optional<int64_t>();
  int64_t value = 0;
  if (!absl::SimpleAtoi(it->second, &value)) {
    return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected an integer, got '", it->second, "'"));
  }
  return std::optional<int64_t>(value);
}

absl::StatusOr<std::optional<relayplan::v1::Point2>> CliFlags::Point(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::optional<relayplan::v1::Point2>();
  auto point = ParsePoint(it->second, "--" + name);
  if (!point.ok()) return point.status();
  return std::optional<relayplan::v1::Point2>(*point);
}

absl::StatusOr<relayplan::v1::Point2> ParsePoint(const std::string& text, const std::string& flag) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  double x = 0.0;
  double y = 0.0;
  if (parts.size() != 2 || !absl::SimpleAtod(absl::StripAsciiWhitespace(parts[0]), &x) ||
      !absl::SimpleAtod(absl::StripAsciiWhitespace(parts[1]), &y) || !std::isfinite(x) || !std::isfinite(y)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": expected X,Y in metres (two finite numbers), got '", text, "'"));
  }
  relayplan::v1::Point2 point;
  point.set_x(x);
  point.set_y(y);
  return point;
}

}  // namespace relayplan::client
