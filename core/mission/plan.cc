#include "core/mission/plan.h"

namespace relayplan {

const char* RobotRoleName(RobotRole role) {
  switch (role) {
    case RobotRole::kIdle:
      return "idle";
    case RobotRole::kRelay:
      return "relay";
    case RobotRole::kPrimary:
      return "primary";
  }
  return "unknown";
}

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kGo:
      return "go";
    case TaskKind::kHold:
      return "hold";
    case TaskKind::kServe:
      return "serve";
  }
  return "unknown";
}

const char* ExecutionModeName(ExecutionMode mode) {
  switch (mode) {
    case ExecutionMode::kPipelined:
      return "pipelined";
    case ExecutionMode::kPaper:
      return "paper";
  }
  return "unknown";
}

}  // namespace relayplan
