#include "client/eval_command.h"

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/progress.h"
#include "core/common/json_string.h"
#include "core/common/status_macros.h"

namespace relayplan::client {
namespace {

absl::StatusOr<std::vector<std::string>> Words(const CliFlags& flags, const std::string& name) {
  std::vector<std::string> words;
  for (const std::string& part :
       std::vector<std::string>(absl::StrSplit(*flags.String(name), ',', absl::SkipWhitespace()))) {
    words.emplace_back(absl::StripAsciiWhitespace(part));
  }
  if (words.empty()) return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected a comma-separated list"));
  return words;
}

absl::StatusOr<std::vector<int>> Ints(const CliFlags& flags, const std::string& name) {
  RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> words, Words(flags, name));
  std::vector<int> values;
  for (const std::string& word : words) {
    int value = 0;
    if (!absl::SimpleAtoi(word, &value) || value <= 0) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, ": expected positive integers, got '", word, "'"));
    }
    values.push_back(value);
  }
  return values;
}

// "1-10" or "1,4,7" (ranges and single seeds may be mixed).
absl::StatusOr<std::vector<uint64_t>> Seeds(const CliFlags& flags) {
  RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> words, Words(flags, "seeds"));
  std::vector<uint64_t> seeds;
  for (const std::string& word : words) {
    const std::vector<std::string> ends = absl::StrSplit(word, '-');
    uint64_t first = 0;
    uint64_t last = 0;
    const bool ok = ends.size() == 1 ? absl::SimpleAtoi(ends[0], &first) && (last = first, true)
                                     : ends.size() == 2 && absl::SimpleAtoi(ends[0], &first) &&
                                           absl::SimpleAtoi(ends[1], &last) && first <= last;
    if (!ok || last - first >= 100000) {
      return absl::InvalidArgumentError(absl::StrCat("--seeds: expected N, A-B or a list of them, got '", word, "'"));
    }
    for (uint64_t s = first; s <= last; ++s) seeds.push_back(s);
  }
  return seeds;
}

absl::StatusOr<double> Number(const CliFlags& flags, const std::string& name, double current) {
  RELAYPLAN_ASSIGN_OR_RETURN(const std::optional<double> value, flags.Double(name));
  return value.value_or(current);
}

}  // namespace

const std::set<std::string>& EvalCommandFlags() {
  static const std::set<std::string>* const flags = new std::set<std::string>{
      "help",  "json",       "quiet",       "config",         "out",     "maps",           "bs",
      "robots", "goals",     "seeds",       "strategies",     "executions", "threads",     "tour-budget-ms",
      "range-m", "speed-mps", "service-time-s", "cache-mib", "paper-tree", "no-auto-ls", "replan-auto"};
  return *flags;
}

const char* EvalCommandHelp() {
  return "relayctl eval --out FILE.csv [--config FILE.yaml|.json] [--maps office,NAME=FILE,...]\n"
         "  [--bs extreme,centre] [--robots 5,10,20,50] [--goals 100,200,500] [--seeds 1-10]\n"
         "  [--strategies all,auto|S1,C1,...] [--executions paper,pipelined] [--threads N]\n"
         "  [--tour-budget-ms MS] [--range-m R] [--speed-mps V] [--service-time-s T] [--cache-mib MIB]\n"
         "  [--paper-tree] [--no-auto-ls] [--replan-auto] [--quiet] [--json]\n"
         "  runs a grid of instances in-process (default: the paper's Sect. 6 grid on the embedded map)\n"
         "  and appends one CSV row per (map, BS, robots, goals, seed, strategy, execution); rows\n"
         "  already in FILE.csv are skipped, so an interrupted run resumes (columns: client/eval_runner.h)\n"
         "  --paper-tree: goals of clusters too big for the team stay unserved (no fewest-hop clusters)\n"
         "  --no-auto-ls: the AUTO rows do not run LS (the local search strategy)\n"
         "  --replan-auto: plan every AUTO row (default: derived from the instance's other rows when they hold\n"
         "  every plan AUTO compares)\n";
}

absl::StatusOr<eval::EvalConfig> EvalConfigFromFlags(const CliFlags& flags) {
  eval::EvalConfig config = eval::PaperGrid();
  if (flags.Has("config")) {
    RELAYPLAN_ASSIGN_OR_RETURN(config, eval::LoadConfigFile(*flags.String("config")));
  }
  if (flags.Has("maps")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> words, Words(flags, "maps"));
    config.maps.clear();
    for (const std::string& word : words) {
      eval::EvalMap map;
      const size_t equals = word.find('=');
      if (word == "office" || word == "default") {
        map.name = "office";
      } else if (equals != std::string::npos) {
        map.name = word.substr(0, equals);
        map.file = word.substr(equals + 1);
      } else {
        map.file = word;
        map.name = std::filesystem::path(word).stem().string();
      }
      config.maps.push_back(std::move(map));
    }
  }
  if (flags.Has("bs")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> names, Words(flags, "bs"));
    for (eval::EvalMap& map : config.maps) map.base_stations = names;
  }
  if (flags.Has("robots")) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.robots, Ints(flags, "robots"));
  }
  if (flags.Has("goals")) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.goals, Ints(flags, "goals"));
  }
  if (flags.Has("seeds")) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.seeds, Seeds(flags));
  }
  if (flags.Has("strategies")) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.strategies, eval::ParseStrategyList(*flags.String("strategies"), "--strategies"));
  }
  if (flags.Has("executions")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> names, Words(flags, "executions"));
    config.executions.clear();
    for (const std::string& name : names) {
      RELAYPLAN_ASSIGN_OR_RETURN(const eval::ExecutionMode mode, eval::ParseExecutionMode(name, "--executions"));
      config.executions.push_back(mode);
    }
  }
  if (flags.Has("threads")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> threads, Ints(flags, "threads"));
    config.threads = threads.front();
  }
  if (flags.Has("tour-budget-ms")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> ms, Ints(flags, "tour-budget-ms"));
    config.tour_budget = std::chrono::milliseconds(ms.front());
  }
  if (flags.Has("cache-mib")) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> mib, Ints(flags, "cache-mib"));
    config.cache_mib = mib.front();
  }
  if (flags.Bool("paper-tree")) config.fewest_hop_clusters = false;
  if (flags.Bool("no-auto-ls")) config.auto_local_search = false;
  if (flags.Bool("replan-auto")) config.derive_auto = false;
  RELAYPLAN_ASSIGN_OR_RETURN(config.range_m, Number(flags, "range-m", config.range_m));
  RELAYPLAN_ASSIGN_OR_RETURN(config.speed_mps, Number(flags, "speed-mps", config.speed_mps));
  RELAYPLAN_ASSIGN_OR_RETURN(config.service_time_s, Number(flags, "service-time-s", config.service_time_s));
  absl::Status valid = eval::ValidateConfig(config);
  if (!valid.ok()) return absl::InvalidArgumentError(absl::StrCat("config: ", valid.message()));
  return config;
}

absl::Status RunEvalCommand(const CliFlags& flags) {
  if (!flags.Has("out")) return absl::InvalidArgumentError("--out: required (the CSV file to write or resume)");
  RELAYPLAN_ASSIGN_OR_RETURN(const eval::EvalConfig config, EvalConfigFromFlags(flags));
  Progress progress("eval", !flags.Bool("quiet"));
  RELAYPLAN_ASSIGN_OR_RETURN(
      const eval::EvalSummary summary,
      eval::RunEvaluation(config, *flags.String("out"),
                          [&](const eval::EvalProgress& p) { progress.SetStage(eval::ProgressText(p)); }));
  progress.Stop();
  const eval::EvalProgress& p = summary.progress;
  if (flags.Bool("json")) {
    std::cout << absl::StrFormat(
        "{\"out\": %s, \"rows_done\": %d, \"rows_skipped\": %d, \"rows_failed\": %d, \"seconds\": %.3f}\n",
        JsonString(summary.out_path), p.rows_done, p.rows_skipped, p.rows_failed,
        std::chrono::duration<double>(p.elapsed).count());
  } else {
    std::cout << "eval: " << p.rows_done << " rows written to " << summary.out_path << " (" << p.rows_skipped
              << " already there, " << p.rows_failed << " failed) in "
              << absl::StrFormat("%.1f s", std::chrono::duration<double>(p.elapsed).count()) << "\n";
  }
  return absl::OkStatus();
}

}  // namespace relayplan::client
