#include "client/relayctl/command.h"

#include "absl/strings/str_join.h"
#include "client/eval_command.h"

namespace relayplan::client {

const FlagSet kMapFlags = {"map", "resolution", "default-map", "unknown-is-free"};
const FlagSet kRemoteFlags = {"server", "local", "timeout-s", "tls", "tls-ca", "tls-cert", "tls-key",
                              "tls-server-name"};
const FlagSet kGoalFlags = {"goals", "random-goals", "seed"};
const FlagSet kRobotFlags = {"robots", "robots-at"};
const FlagSet kBooleanFlags = {"default-map", "unknown-is-free", "local", "json", "clearance", "help", "quiet", "tls",
                                "paper-tree", "no-auto-ls", "replan-auto"};

std::string Command::name() const { return absl::StrJoin(words, " "); }

FlagSet Union(std::initializer_list<FlagSet> sets, std::initializer_list<const char*> extra) {
  FlagSet all = {"help", "json", "quiet"};
  for (const FlagSet& set : sets) all.insert(set.begin(), set.end());
  for (const char* name : extra) all.insert(name);
  return all;
}

Command EvalCommand() { return {{"eval"}, EvalCommandFlags(), EvalCommandHelp(), RunEvalCommand}; }

std::vector<Command> AllCommands() {
  return {MapInfoCommand(),  MapExportCommand(), FieldCommand(),    RelayTreeCommand(), OrderCommand(),
          AllocateCommand(), PlanCommand(),      SimulateCommand(), HealthCommand(),    EvalCommand()};
}

}  // namespace relayplan::client
