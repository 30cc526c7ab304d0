// relayctl: the command-line client of relayplan (DESIGN.md "The CLI
// contract"). Run `relayctl --help` for the commands and `relayctl CMD
// --help` for each command's flags. CLI11 reads the command line; each
// subcommand lives in its own file of this folder (command.h).
//
// Exit codes: 0 success, 2 bad input (one line on stderr; includes the
// server's INVALID_ARGUMENT / FAILED_PRECONDITION with the field paths), 1
// any other failure.
#include <algorithm>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "client/cli_flags.h"
#include "client/relayctl/command.h"
#include "client/status_text.h"
#include "core/common/allocator_tuning.h"

namespace relayplan::client {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

constexpr const char kUsage[] = R"(relayctl: plan robot relay-chain deployments (relayplan)

usage: relayctl COMMAND [FLAGS]   (relayctl COMMAND --help for details)

  map info    (map flags) [--json]            size, resolution, origin, cell counts, digest
  map export  (map flags) --out FILE.yaml     write the map as a ROS map (YAML + PGM)
  field       (map flags) --from X,Y [--clearance] [--png FILE] [--json]
  relay-tree  (map flags) --bs ... (goals) [--range-m R] [--json] [--svg FILE] [--png FILE]
  order       (map flags) --tree TREE.json (robots) --strategy S1..S8|C1..C9 [--json]
  allocate    (map flags) --tree TREE.json --order ORDER.json (robots) [--speed-mps V]
              [--service-time-s T] [--execution pipelined|paper] [--path-detail full|corners]
              [--json] [--svg FILE] [--png FILE] [--html FILE]
  plan        (map flags) --bs ... (goals) (robots) [--strategy S1..C9|auto] [--range-m R]
              [--speed-mps V] [--service-time-s T] [--execution pipelined|paper]
              [--path-detail full|corners] [--auto-team-sizes ladder|every]
              [--json] [--svg FILE] [--png FILE] [--html FILE]
              (--html: the plan viewer, one self-contained page with a time slider)
  simulate    (map flags) --plan PLAN.json [--delay D] [--seed K] [--json]   delays vs the task graph
  health      [--server HOST:PORT] [--service NAME]
  eval        --out FILE.csv [--config FILE.yaml] [grid flags]   the paper's Sect. 6 grid, in-process

map flags:   --map FILE (.yaml ROS map_server, .map MovingAI with --resolution M) | --default-map
             [--unknown-is-free]
base station: --bs X,Y (metres) | --bs centre | --bs extreme (default map only)
goals:       --goals FILE.csv (header id,x,y) | --random-goals N [--seed S] (seed 1)
robots:      --robots N (at the BS) | --robots-at FILE.csv (header id,x,y)
server:      --server HOST:PORT (default 127.0.0.1:50051) | --local (in-process core)
             [--timeout-s T] [--tls] [--tls-ca PEM] [--tls-cert PEM --tls-key PEM] [--tls-server-name N]
output:      a short summary, or --json (the response message in protobuf JSON); --quiet hides progress

exit codes:  0 success, 2 bad input (one line on stderr), 1 other failures
)";

constexpr const char kMapUsage[] = "relayctl map info | relayctl map export (see --help of each)\n";

// A CLI11 (sub)command that keeps unknown words for us to name and takes at
// most one subcommand (so a later word is never read as another command).
// Help is relayctl's own ("--help" anywhere after the command's words), so
// CLI11's help flag is off.
CLI::App* AddCommandApp(CLI::App& parent, const std::string& word) {
  CLI::App* app = parent.add_subcommand(word);
  app->set_help_flag();
  app->allow_extras();
  app->require_subcommand(0, 1);
  return app;
}

int Fail(const std::string& command, const absl::Status& status) {
  std::cerr << "relayctl " << command << ": " << DescribeStatus(status) << "\n";
  return IsBadInput(status) ? kExitBadInput : kExitFailure;
}

int UnknownCommand(const std::string& words) {
  std::cerr << "relayctl: unknown command '" << words << "' (relayctl --help lists the commands)\n";
  return kExitBadInput;
}

bool IsHelpWord(const std::string& arg) { return arg == "--help" || arg == "-h"; }

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return kExitBadInput;
  }
  if (IsHelpWord(args[0]) || args[0] == "help") {
    std::cout << kUsage;
    return kExitOk;
  }

  CLI::App app;
  app.set_help_flag();
  app.allow_extras();
  app.require_subcommand(0, 1);
  CLI::App* map_app = AddCommandApp(app, "map");
  const std::vector<Command> commands = AllCommands();
  std::vector<std::pair<const Command*, CLI::App*>> apps;
  for (const Command& command : commands) {
    CLI::App* command_app = AddCommandApp(command.words.size() == 2 ? *map_app : app, command.words.back());
    CliFlags::Declare(*command_app, command.flags, kBooleanFlags);
    apps.emplace_back(&command, command_app);
  }

  // A bare "--" is no flag here (CLI11 would end the flags with it).
  const auto end_of_flags = std::find(args.begin(), args.end(), "--");
  absl::Status empty_boolean;
  std::vector<std::string> reversed = ArgsForCli11({args.begin(), end_of_flags}, kBooleanFlags, &empty_boolean);
  std::reverse(reversed.begin(), reversed.end());
  absl::Status parsed = absl::OkStatus();
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& error) {
    parsed = StatusFromParseError(error);
  }

  // Which command: the first one or two words.
  if (!app.remaining().empty()) return UnknownCommand(app.remaining().front());
  if (app.get_subcommands().empty()) return UnknownCommand(args[0]);
  const CLI::App* chosen = app.get_subcommands().front();
  if (chosen == map_app) {
    const std::vector<std::string> after_map = map_app->remaining();
    if (!after_map.empty() && after_map.front() == "--help") {
      std::cout << kMapUsage;
      return kExitOk;
    }
    if (!after_map.empty() && after_map.front().rfind("--", 0) != 0) return UnknownCommand("map " + after_map.front());
    if (!after_map.empty() || map_app->get_subcommands().empty()) {
      std::cerr << "relayctl map: expected a subcommand: info or export\n";
      return kExitBadInput;
    }
    chosen = map_app->get_subcommands().front();
  }
  const Command& command =
      *std::find_if(apps.begin(), apps.end(), [&](const auto& entry) { return entry.second == chosen; })->first;
  const std::string name = command.name();
  const auto rest = args.begin() + static_cast<std::ptrdiff_t>(command.words.size());
  if (std::any_of(rest, args.end(), IsHelpWord)) {
    std::cout << command.help;
    return kExitOk;
  }
  if (!parsed.ok()) return Fail(name, parsed);
  auto flags = CliFlags::FromParsed(*chosen, kBooleanFlags, "relayctl " + name);
  if (flags.ok() && !empty_boolean.ok()) flags = empty_boolean;
  if (flags.ok() && end_of_flags != args.end()) {
    flags = absl::InvalidArgumentError(absl::StrCat("relayctl ", name,
                                                    ": unexpected argument '--' (flags start with --; see relayctl ",
                                                    name, " --help)"));
  }
  absl::Status status = flags.ok() ? command.run(*flags) : flags.status();
  std::cout.flush();
  if (status.ok()) return kExitOk;
  return Fail(name, status);
}

}  // namespace
}  // namespace relayplan::client

int main(int argc, char** argv) {
  relayplan::KeepFreedMemoryForReuse();
  return relayplan::client::Main(argc, argv);
}
