// `relayctl eval`: the evaluation runner (client/eval_runner.h) on the
// command line, in-process (no server), with a progress line and an ETA on
// stderr.
//
//   relayctl eval --out FILE.csv [--config FILE.yaml|.json]
//     [--maps office,NAME=FILE,...] [--bs extreme,centre] [--robots 5,10,20,50]
//     [--goals 100,200,500] [--seeds 1-10|1,4,7] [--strategies all,auto|S1,C1,...]
//     [--executions paper,pipelined] [--threads N] [--tour-budget-ms MS]
//     [--range-m R] [--speed-mps V] [--service-time-s T] [--cache-mib MIB]
//     [--quiet] [--json]
//
// Without --config the grid is PaperGrid() (the paper's Sect. 6 on the
// embedded map); each flag replaces that field of the config. A map file in
// --maps is named after its stem unless given as NAME=FILE. --bs applies to
// every map. The run is restartable: rows already in --out are skipped.
//
// Status codes: InvalidArgument naming the flag (exit 2); those of
// RunEvaluation otherwise.
// Thread safety: call from one thread.
#ifndef RELAYPLAN_CLIENT_EVAL_COMMAND_H_
#define RELAYPLAN_CLIENT_EVAL_COMMAND_H_

#include <set>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli_flags.h"
#include "client/eval_runner.h"

namespace relayplan::client {

// The flags `relayctl eval` accepts (help, json and quiet included) and its
// --help text.
[[nodiscard]] const std::set<std::string>& EvalCommandFlags();
[[nodiscard]] const char* EvalCommandHelp();

// The config the flags describe (--config or PaperGrid(), then the flags).
[[nodiscard]] absl::StatusOr<eval::EvalConfig> EvalConfigFromFlags(const CliFlags& flags);

[[nodiscard]] absl::Status RunEvalCommand(const CliFlags& flags);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_EVAL_COMMAND_H_
