"""Errors of the relayplan client: a gRPC status with its decoded details.

Every failed call raises RelayplanError (or a subclass) carrying the status
code name, the message and the google.rpc details the server attached
(BadRequest field violations, ErrorInfo, RetryInfo). The same classes are
raised for the HTTP/JSON endpoint's google.rpc.Status bodies.
"""
from dataclasses import dataclass, field
from typing import Dict, List, Optional


@dataclass(frozen=True)
class FieldViolation:
    """One bad field: a proto field path such as "goals[3].position.x"."""
    field: str
    description: str


@dataclass
class RelayplanError(Exception):
    """A failed call. `code` is the gRPC code name ("INVALID_ARGUMENT")."""
    code: str
    message: str
    violations: List[FieldViolation] = field(default_factory=list)
    reason: str = ""              # ErrorInfo.reason, e.g. LIMIT_EXCEEDED, MAP_NOT_CACHED
    domain: str = ""              # ErrorInfo.domain ("relayplan.dev")
    metadata: Dict[str, str] = field(default_factory=dict)  # ErrorInfo.metadata
    retry_delay_s: Optional[float] = None  # RetryInfo.retry_delay, seconds

    def __str__(self):
        text = f"{self.code}: {self.message}"
        if self.reason:
            text += f" [{self.reason}]"
        for violation in self.violations:
            text += f"\n  {violation.field}: {violation.description}"
        return text

    @property
    def fields(self) -> List[str]:
        """The field paths of the BadRequest violations, in order."""
        return [violation.field for violation in self.violations]


class InvalidArgumentError(RelayplanError):
    """INVALID_ARGUMENT: `violations` names each bad field."""


class MapNotCachedError(RelayplanError):
    """FAILED_PRECONDITION with reason MAP_NOT_CACHED: send the grid."""


class ResourceExhaustedError(RelayplanError):
    """RESOURCE_EXHAUSTED: the server is saturated; see retry_delay_s."""


class DeadlineExceededError(RelayplanError):
    """DEADLINE_EXCEEDED: the call's deadline passed."""


class UnavailableError(RelayplanError):
    """UNAVAILABLE: no server answered (after the retries)."""


_CLASSES = {
    "INVALID_ARGUMENT": InvalidArgumentError,
    "RESOURCE_EXHAUSTED": ResourceExhaustedError,
    "DEADLINE_EXCEEDED": DeadlineExceededError,
    "UNAVAILABLE": UnavailableError,
}

# google.rpc.Code numbers -> names (grpc.StatusCode has the same order).
CODE_NAMES = ["OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND",
              "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED",
              "OUT_OF_RANGE", "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"]


def from_rpc_status(code_name, message, rpc_status=None):
    """Builds the error for a code name and an optional google.rpc.Status message."""
    from relayplan._protos import error_details_pb2
    violations, reason, domain, metadata, retry_delay = [], "", "", {}, None
    if rpc_status is not None:
        for detail in rpc_status.details:
            if detail.Is(error_details_pb2.BadRequest.DESCRIPTOR):
                bad = error_details_pb2.BadRequest()
                detail.Unpack(bad)
                violations += [FieldViolation(v.field, v.description) for v in bad.field_violations]
            elif detail.Is(error_details_pb2.ErrorInfo.DESCRIPTOR):
                info = error_details_pb2.ErrorInfo()
                detail.Unpack(info)
                reason, domain, metadata = info.reason, info.domain, dict(info.metadata)
            elif detail.Is(error_details_pb2.RetryInfo.DESCRIPTOR):
                retry = error_details_pb2.RetryInfo()
                detail.Unpack(retry)
                retry_delay = retry.retry_delay.seconds + retry.retry_delay.nanos / 1e9
    cls = _CLASSES.get(code_name, RelayplanError)
    if code_name == "FAILED_PRECONDITION" and reason == "MAP_NOT_CACHED":
        cls = MapNotCachedError
    return cls(code=code_name, message=message, violations=violations, reason=reason, domain=domain,
               metadata=metadata, retry_delay_s=retry_delay)


def from_grpc_error(error):
    """Builds the error for a grpc.RpcError (details from grpc-status-details-bin)."""
    from relayplan._protos import status_pb2
    rpc_status = None
    for key, value in (error.trailing_metadata() or ()):
        if key == "grpc-status-details-bin":
            rpc_status = status_pb2.Status()
            try:
                rpc_status.ParseFromString(value)
            except Exception:  # a malformed trailer: keep code and message
                rpc_status = None
    return from_rpc_status(error.code().name, error.details() or "", rpc_status)
