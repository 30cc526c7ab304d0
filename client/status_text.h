// One-line descriptions of errors for people and scripts, with the
// google.rpc details (AIP-193) the server attached: BadRequest field
// violations (proto field paths), ErrorInfo reason and metadata, RetryInfo.
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_CLIENT_STATUS_TEXT_H_
#define RELAYPLAN_CLIENT_STATUS_TEXT_H_

#include <string>

#include "absl/status/status.h"

namespace relayplan::client {

// "INVALID_ARGUMENT: goals[3].position.x: must be finite (and 1 more problem)
// [goals[3].position.x: must be finite; goals[4].id: duplicate id]" — the
// code, the message, then every BadRequest violation not already in the
// message, the ErrorInfo reason when it adds something, and RetryInfo's delay.
// Never contains a newline.
[[nodiscard]] std::string DescribeStatus(const absl::Status& status);

// The codes relayctl reports as bad input (exit code 2): INVALID_ARGUMENT,
// FAILED_PRECONDITION and OUT_OF_RANGE.
[[nodiscard]] bool IsBadInput(const absl::Status& status);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_STATUS_TEXT_H_
