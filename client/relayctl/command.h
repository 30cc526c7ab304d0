// relayctl's subcommands (DESIGN.md "The CLI contract"): each one is a
// Command, defined in its own file of client/relayctl/ and listed by
// AllCommands(); main.cc hands them to CLI11.
//
// Thread safety: plain values; a command's `run` is called once, from main.
#ifndef RELAYPLAN_CLIENT_RELAYCTL_COMMAND_H_
#define RELAYPLAN_CLIENT_RELAYCTL_COMMAND_H_

#include <functional>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/cli_flags.h"

namespace relayplan::client {

using FlagSet = std::set<std::string>;

struct Command {
  std::vector<std::string> words;  // {"plan"}, {"map", "info"}
  FlagSet flags;                   // every flag it accepts (names without "--")
  std::string help;                // `relayctl WORDS --help`
  std::function<absl::Status(const CliFlags&)> run;

  [[nodiscard]] std::string name() const;  // "map info"
};

// The flag groups of the contract.
extern const FlagSet kMapFlags;     // --map --resolution --default-map --unknown-is-free
extern const FlagSet kRemoteFlags;  // --server --local --timeout-s --tls*
extern const FlagSet kGoalFlags;    // --goals --random-goals --seed
extern const FlagSet kRobotFlags;   // --robots --robots-at
// The flags of every command that take no value.
extern const FlagSet kBooleanFlags;

// help, json and quiet, the `sets` and the `extra` names.
[[nodiscard]] FlagSet Union(std::initializer_list<FlagSet> sets, std::initializer_list<const char*> extra);

// One per file.
[[nodiscard]] Command MapInfoCommand();
[[nodiscard]] Command MapExportCommand();
[[nodiscard]] Command FieldCommand();
[[nodiscard]] Command RelayTreeCommand();
[[nodiscard]] Command OrderCommand();
[[nodiscard]] Command AllocateCommand();
[[nodiscard]] Command PlanCommand();
[[nodiscard]] Command SimulateCommand();
[[nodiscard]] Command HealthCommand();
[[nodiscard]] Command EvalCommand();

// In the order of `relayctl --help`.
[[nodiscard]] std::vector<Command> AllCommands();

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_RELAYCTL_COMMAND_H_
