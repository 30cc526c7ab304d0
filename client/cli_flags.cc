#include "client/cli_flags.h"

#include <algorithm>
#include <cmath>

#include "CLI/CLI.hpp"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace relayplan::client {
namespace {

std::string FlagName(const CLI::Option& option) { return option.get_lnames().front(); }

}  // namespace

void CliFlags::Declare(CLI::App& app, const std::set<std::string>& allowed, const std::set<std::string>& boolean) {
  app.allow_extras();
  for (const std::string& name : allowed) {
    if (boolean.count(name) > 0) {
      app.add_flag("--" + name);
    } else {
      app.add_option("--" + name)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    }
  }
}

absl::StatusOr<CliFlags> CliFlags::FromParsed(const CLI::App& app, const std::set<std::string>& boolean,
                                              const std::string& command) {
  const std::vector<std::string> leftover = app.remaining();
  if (!leftover.empty()) {
    const std::string& arg = leftover.front();
    if (arg.size() < 3 || !absl::StartsWith(arg, "--")) {
      return absl::InvalidArgumentError(
          absl::StrCat(command, ": unexpected argument '", arg, "' (flags start with --; see ", command, " --help)"));
    }
    const std::string name = arg.substr(2, arg.find('=') == std::string::npos ? std::string::npos : arg.find('=') - 2);
    return absl::InvalidArgumentError(
        absl::StrCat(command, ": unknown flag --", name, " (", command, " --help lists the flags)"));
  }
  std::set<const CLI::Option*> seen;
  for (const CLI::Option* option : app.parse_order()) {
    if (!seen.insert(option).second) {
      return absl::InvalidArgumentError(absl::StrCat(command, ": --", FlagName(*option), " is given twice"));
    }
  }
  CliFlags flags;
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0) continue;
    const std::string name = FlagName(*option);
    const std::string& value = option->results().front();
    if (boolean.count(name) > 0 && value != "true" && value != "false" && value != "1" && value != "0") {
      return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected true or false, got '", value, "'"));
    }
    flags.values_[name] = value;
  }
  return flags;
}

absl::StatusOr<CliFlags> CliFlags::Parse(const std::vector<std::string>& args, const std::set<std::string>& allowed,
                                         const std::set<std::string>& boolean, const std::string& command) {
  CLI::App app;
  app.set_help_flag();
  Declare(app, allowed, boolean);
  absl::Status problem;
  std::vector<std::string> reversed = ArgsForCli11(args, boolean, &problem);
  std::reverse(reversed.begin(), reversed.end());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& error) {
    return StatusFromParseError(error);
  }
  absl::StatusOr<CliFlags> flags = FromParsed(app, boolean, command);
  if (flags.ok() && !problem.ok()) return problem;
  return flags;
}

std::vector<std::string> ArgsForCli11(const std::vector<std::string>& args, const std::set<std::string>& boolean,
                                      absl::Status* problem) {
  std::vector<std::string> out;
  out.reserve(args.size());
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    if (!absl::StartsWith(arg, "--") || eq + 1 != arg.size()) {
      out.push_back(arg);
      continue;
    }
    const std::string name = arg.substr(2, eq - 2);
    out.push_back(arg.substr(0, eq));
    if (boolean.count(name) == 0) {
      out.emplace_back();
    } else if (problem->ok()) {
      *problem = absl::InvalidArgumentError(absl::StrCat("--", name, ": expected true or false, got ''"));
    }
  }
  return out;
}

absl::Status StatusFromParseError(const CLI::ParseError& error) {
  const std::string text = error.what();
  // CLI11 2.1: "--map: 1 required TEXT missing" (ArgumentMismatch::TypedAtLeast).
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr && absl::EndsWith(text, " missing") &&
      absl::StartsWith(text, "--")) {
    return absl::InvalidArgumentError(absl::StrCat(text.substr(0, text.find(':')), ": missing value"));
  }
  return absl::InvalidArgumentError(text);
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
