// relayctl's flags. CLI11 reads the command line (subcommands, `--name value`
// and `--name=value`, boolean flags that take no value: `--json`, or
// `--json=false`); CliFlags holds what one subcommand was given. Each
// subcommand accepts a fixed set of flags; anything else is an error naming
// the flag, so a typo never passes silently. A flag given twice is an error
// too.
//
// Getters parse on demand, in the order the subcommand needs its inputs, and
// return InvalidArgument naming the flag ("--range-m: expected a finite
// number, got 'ten'"); relayctl turns those into exit code 2.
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

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "relayplan/v1/grid.pb.h"

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace relayplan::client {

class CliFlags {
 public:
  // Declares `allowed` (flag names without "--") on a CLI11 (sub)command:
  // the `boolean` ones as flags without a value, the others as options with
  // one. Leftover words are kept (allow_extras) so that FromParsed can name
  // them. `app` must have no help flag of CLI11's own: "--help" is one of the
  // flags (relayctl prints a command's help itself).
  static void Declare(CLI::App& app, const std::set<std::string>& allowed, const std::set<std::string>& boolean);

  // The flags `app` (declared with Declare) was given. InvalidArgument for a
  // leftover word (an unknown flag or a stray argument), a flag given twice,
  // or a boolean flag whose value is not true, false, 1 or 0. `command` is
  // used in messages ("relayctl plan").
  [[nodiscard]] static absl::StatusOr<CliFlags> FromParsed(const CLI::App& app, const std::set<std::string>& boolean,
                                                           const std::string& command);

  // Declare + CLI11 + FromParsed on `args` (the words after the subcommand).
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

// The words as CLI11 is to read them: "--name=" (an empty value) for a flag
// that takes a value becomes "--name" "" (CLI11 would take the next word).
// "--name=" for a boolean flag becomes "--name" and sets `*problem` to the
// InvalidArgument an empty value deserves (CLI11 would read it as true).
[[nodiscard]] std::vector<std::string> ArgsForCli11(const std::vector<std::string>& args,
                                                    const std::set<std::string>& boolean, absl::Status* problem);

// InvalidArgument for a CLI11 parse error: "--map: missing value" when a flag
// that takes a value ends the command line, CLI11's own text otherwise.
[[nodiscard]] absl::Status StatusFromParseError(const CLI::ParseError& error);

// "X,Y" -> point; InvalidArgument naming `flag`.
[[nodiscard]] absl::StatusOr<relayplan::v1::Point2> ParsePoint(const std::string& text, const std::string& flag);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_CLI_FLAGS_H_
