// relayctl's command line: a subcommand (one or two words, e.g. "plan" or
// "map info") followed by flags, parsed by hand because absl flags have no
// subcommands. Flags are `--name value` or `--name=value`; boolean flags take
// no value (`--json`, or `--json=false`). Each subcommand accepts a fixed set
// of flags; anything else is an error naming the flag, so a typo never
// passes silently. A flag given twice is an error too.
//
// Getters parse on demand and return InvalidArgument naming the flag
// ("--range-m: expected a number, got 'ten'"); relayctl turns those into
// exit code 2.
//
// Thread safety: plain values.
#ifndef RELAYPLAN_CLIENT_CLI_FLAGS_H_
#define RELAYPLAN_CLIENT_CLI_FLAGS_H_

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "relayplan/v1/grid.pb.h"

namespace relayplan::client {

class CliFlags {
 public:
  // Parses `args` (the words after the subcommand) against `allowed` (flag
  // names without "--") and `boolean` (the subset that takes no value).
  // `command` is used in messages ("relayctl plan").
  [[nodiscard]] static absl::StatusOr<CliFlags> Parse(const std::vector<std::string>& args,
                                                      const std::set<std::string>& allowed,
                                                      const std::set<std::string>& boolean,
                                                      const std::string& command);

  [[nodiscard]] bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // A boolean flag: false when absent.
  [[nodiscard]] bool Bool(const std::string& name) const;
  [[nodiscard]] std::optional<std::string> String(const std::string& name) const;
  // Finite numbers.
  [[nodiscard]] absl::StatusOr<std::optional<double>> Double(const std::string& name) const;
  [[nodiscard]] absl::StatusOr<std::optional<int64_t>> Int(const std::string& name) const;
  // "X,Y" in metres, both finite.
  [[nodiscard]] absl::StatusOr<std::optional<relayplan::v1::Point2>> Point(const std::string& name) const;

 private:
  std::map<std::string, std::string> values_;
};

// "X,Y" -> point; InvalidArgument naming `flag`.
[[nodiscard]] absl::StatusOr<relayplan::v1::Point2> ParsePoint(const std::string& text, const std::string& flag);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_CLI_FLAGS_H_
