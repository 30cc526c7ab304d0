"""Client: the Python client of relayplan.v1.DeploymentPlanner.

What it adds to the generated stub (as the C++ DeploymentPlannerClient does):
- The digest handshake (DESIGN.md "Service"): a request that carries its grid
  is sent with MapRef{digest} only; when the replica answers
  FAILED_PRECONDITION / MAP_NOT_CACHED the same request is resent once with
  the grid. A request that names its map by digest is sent as it is.
- `x-map-digest` metadata on every planning call (load balancers hash it).
- A deadline per call (`deadline_s`, seconds; the client's default otherwise).
- Retries within the deadline: UNAVAILABLE with exponential backoff, and
  RESOURCE_EXHAUSTED after the delay its RetryInfo asks for (planning calls
  are pure functions of the request, so a retry is safe).
- Errors as RelayplanError subclasses with the decoded google.rpc details
  (InvalidArgumentError.violations holds the BadRequest field paths).
- Typed calls: plan(map, base_station, goals, robots, strategy="auto").

Thread safety: a Client may be shared by threads (gRPC channels multiplex);
`last_handshake` is per thread.
"""
import random
import threading
import time
from dataclasses import dataclass

import grpc

from relayplan import errors
from relayplan._protos import grid_pb2, plan_pb2, planner_service_pb2 as service_pb2, planner_service_pb2_grpc
from relayplan._protos import common_pb2, relay_tree_pb2
from relayplan.maps import grid_digest, load_map

_SEQUENTIAL = {f"S{k}": 1 + k for k in range(1, 9)}
_CONCURRENT = {f"C{k}": 9 + k for k in range(1, 10)}
_LOCAL_SEARCH = {"LS": common_pb2.STRATEGY_LS_LOCAL_SEARCH}


def strategy_value(strategy):
    """The Strategy enum value of "auto", "S1".."S8", "C1".."C9", "LS", a full enum name, or an int."""
    if isinstance(strategy, int):
        return strategy
    text = str(strategy).strip()
    upper = text.upper()
    if upper == "AUTO":
        return common_pb2.STRATEGY_AUTO
    if upper in _SEQUENTIAL:
        return _SEQUENTIAL[upper]
    if upper in _CONCURRENT:
        return _CONCURRENT[upper]
    if upper in _LOCAL_SEARCH:
        return _LOCAL_SEARCH[upper]
    try:
        return common_pb2.Strategy.Value(upper)
    except ValueError:
        raise errors.InvalidArgumentError(
            code="INVALID_ARGUMENT", message=f"strategy: unknown '{text}' (auto, S1..S8, C1..C9, LS)",
            violations=[errors.FieldViolation("strategy", f"unknown strategy '{text}'")]) from None


def strategy_short_name(value):
    """"C1", "S3", "LS", "AUTO" for a Strategy enum value."""
    for table in (_SEQUENTIAL, _CONCURRENT, _LOCAL_SEARCH):
        for name, number in table.items():
            if number == value:
                return name
    return common_pb2.Strategy.Name(value).replace("STRATEGY_", "")


@dataclass
class HandshakeInfo:
    """What the last planning call did about the map."""
    digest: str = ""
    sent_grid: bool = False  # the grid travelled (after MAP_NOT_CACHED)
    attempts: int = 0        # RPCs issued, retries included


def _point(value):
    if isinstance(value, grid_pb2.Point2):
        return value
    if isinstance(value, dict):
        return grid_pb2.Point2(x=float(value["x"]), y=float(value["y"]))
    x, y = value
    return grid_pb2.Point2(x=float(x), y=float(y))


def _goal(value, index):
    if isinstance(value, relay_tree_pb2.Goal):
        return value
    if isinstance(value, dict):
        return relay_tree_pb2.Goal(id=str(value.get("id", index)), position=_point(value))
    if len(value) == 3:
        return relay_tree_pb2.Goal(id=str(value[0]), position=_point(value[1:]))
    return relay_tree_pb2.Goal(id=str(index), position=_point(value))


def _robot(value, index):
    if isinstance(value, plan_pb2.Robot):
        return value
    if isinstance(value, dict):
        return plan_pb2.Robot(id=str(value.get("id", index)), start_position=_point(value))
    if len(value) == 3:
        return plan_pb2.Robot(id=str(value[0]), start_position=_point(value[1:]))
    return plan_pb2.Robot(id=str(index), start_position=_point(value))


def map_ref(map_value, unknown_is_free=False):
    """A MapRef from an OccupancyGrid, a map file path, a 64-hex digest or a MapRef."""
    if isinstance(map_value, grid_pb2.MapRef):
        return map_value
    ref = grid_pb2.MapRef(unknown_is_free=unknown_is_free)
    if isinstance(map_value, grid_pb2.OccupancyGrid):
        ref.grid.CopyFrom(map_value)
    elif isinstance(map_value, str) and len(map_value) == 64 and all(c in "0123456789abcdef" for c in map_value):
        ref.digest = map_value
    else:
        ref.grid.CopyFrom(load_map(map_value))
    return ref


class Client:
    """A connection to relayplan-server. Use as a context manager or call close()."""

    def __init__(self, target="127.0.0.1:50051", *, deadline_s=120.0, max_attempts=4, initial_backoff_s=0.2,
                 max_backoff_s=2.0, root_certificates=None, private_key=None, certificate_chain=None,
                 tls=False, server_name_override=None, max_message_bytes=64 << 20):
        if not deadline_s > 0:
            raise ValueError("deadline_s: must be > 0")
        if max_attempts < 1:
            raise ValueError("max_attempts: must be >= 1")
        self.target = target
        self.deadline_s = float(deadline_s)
        self.max_attempts = int(max_attempts)
        self.initial_backoff_s = float(initial_backoff_s)
        self.max_backoff_s = float(max_backoff_s)
        options = [("grpc.max_receive_message_length", max_message_bytes),
                   ("grpc.max_send_message_length", max_message_bytes),
                   ("grpc.enable_retries", 0)]  # retries are ours (RetryInfo)
        if server_name_override:
            options.append(("grpc.ssl_target_name_override", server_name_override))
        if tls or root_certificates or certificate_chain:
            credentials = grpc.ssl_channel_credentials(root_certificates, private_key, certificate_chain)
            self._channel = grpc.secure_channel(target, credentials, options=options)
        else:
            self._channel = grpc.insecure_channel(target, options=options)
        self._stub = planner_service_pb2_grpc.DeploymentPlannerStub(self._channel)
        self._health = self._channel.unary_unary(
            "/grpc.health.v1.Health/Check", request_serializer=_encode_health_request,
            response_deserializer=_decode_health_response)
        self._local = threading.local()

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def last_handshake(self):
        """HandshakeInfo of this thread's last planning call."""
        return getattr(self._local, "handshake", HandshakeInfo())

    # --- the four RPCs -----------------------------------------------------
    def compute_relay_tree(self, request, deadline_s=None):
        return self._call(self._stub.ComputeRelayTree, request, deadline_s)

    def order_clusters(self, request, deadline_s=None):
        return self._call(self._stub.OrderClusters, request, deadline_s)

    def allocate(self, request, deadline_s=None):
        return self._call(self._stub.Allocate, request, deadline_s)

    def plan_deployment(self, request, deadline_s=None):
        return self._call(self._stub.PlanDeployment, request, deadline_s)

    # --- typed calls ---------------------------------------------------------
    def plan(self, map, base_station, goals, robots, strategy="auto", *, comm_range_m=0.0, speed_mps=0.0,
             service_time_s=0.0, unknown_is_free=False, validate_only=False, deadline_s=None):
        """PlanDeployment. `map`: OccupancyGrid, file path or digest. Positions are metres:
        (x, y), (id, x, y), {"id", "x", "y"} or messages. `robots`: a count (all at the BS) or a list."""
        request = self.plan_request(map, base_station, goals, robots, strategy, comm_range_m=comm_range_m,
                                    speed_mps=speed_mps, service_time_s=service_time_s,
                                    unknown_is_free=unknown_is_free, validate_only=validate_only)
        return self.plan_deployment(request, deadline_s)

    @staticmethod
    def plan_request(map, base_station, goals, robots, strategy="auto", *, comm_range_m=0.0, speed_mps=0.0,
                     service_time_s=0.0, unknown_is_free=False, validate_only=False):
        """The PlanDeploymentRequest plan() sends."""
        request = service_pb2.PlanDeploymentRequest(
            strategy=strategy_value(strategy), comm_range_m=comm_range_m, speed_mps=speed_mps,
            service_time_s=service_time_s, validate_only=validate_only)
        request.map.CopyFrom(map_ref(map, unknown_is_free))
        request.base_station.CopyFrom(_point(base_station))
        request.goals.extend(_goal(goal, index) for index, goal in enumerate(goals))
        if isinstance(robots, int):
            request.robots.extend(plan_pb2.Robot(id=f"r{index}", start_position=request.base_station)
                                  for index in range(robots))
        else:
            request.robots.extend(_robot(robot, index) for index, robot in enumerate(robots))
        return request

    def health(self, service="", deadline_s=None):
        """grpc.health.v1 Check: "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN" or "UNKNOWN"."""
        try:
            status = self._health(service, timeout=deadline_s or self.deadline_s)
        except grpc.RpcError as error:
            if error.code() == grpc.StatusCode.NOT_FOUND:
                return "SERVICE_UNKNOWN"
            raise errors.from_grpc_error(error) from None
        return {1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}.get(status, "UNKNOWN")

    # --- the handshake and retries ----------------------------------------------
    def _call(self, method, request, deadline_s):
        handshake = HandshakeInfo()
        self._local.handshake = handshake
        deadline = time.monotonic() + (deadline_s if deadline_s else self.deadline_s)
        has_grid = request.map.WhichOneof("map") == "grid"
        handshake.digest = grid_digest(request.map.grid) if has_grid else request.map.digest
        if not has_grid:
            return self._send(method, request, deadline, handshake)
        by_digest = type(request)()
        by_digest.CopyFrom(request)
        by_digest.map.digest = handshake.digest  # clears the grid (oneof)
        try:
            return self._send(method, by_digest, deadline, handshake)
        except errors.MapNotCachedError:
            handshake.sent_grid = True
            return self._send(method, request, deadline, handshake)

    def _send(self, method, request, deadline, handshake):
        metadata = (("x-map-digest", handshake.digest),) if handshake.digest else ()
        backoff = self.initial_backoff_s
        attempt = 0
        while True:
            attempt += 1
            handshake.attempts += 1
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise errors.DeadlineExceededError(code="DEADLINE_EXCEEDED", message="client deadline passed")
            try:
                return method(request, timeout=remaining, metadata=metadata)
            except grpc.RpcError as rpc_error:
                error = errors.from_grpc_error(rpc_error)
            if attempt >= self.max_attempts:
                raise error
            if isinstance(error, errors.UnavailableError):
                delay = random.uniform(0, backoff)  # gRPC's jittered backoff
                backoff = min(backoff * 2, self.max_backoff_s)
            elif isinstance(error, errors.ResourceExhaustedError) and error.retry_delay_s is not None:
                delay = error.retry_delay_s
            else:
                raise error
            if time.monotonic() + delay >= deadline:
                raise error
            time.sleep(delay)


def _encode_health_request(service):
    data = service.encode("utf-8")
    length, prefix = len(data), bytearray()
    while True:  # varint
        byte = length & 0x7F
        length >>= 7
        prefix.append(byte | (0x80 if length else 0))
        if not length:
            break
    return (b"\x0a" + bytes(prefix) + data) if data else b""


def _decode_health_response(data):
    # HealthCheckResponse{status = 1 (enum)}: tag 0x08 then a one-byte varint.
    if len(data) >= 2 and data[0] == 0x08:
        return data[1]
    return 0


def read_points_csv(path):
    """(id, x, y) rows of a CSV with the header `id,x,y` (metres), as relayctl reads --goals/--robots-at."""
    import csv
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [column.strip() for column in next(reader, [])]
        if header != ["id", "x", "y"]:
            raise ValueError(f"{path}: the header must be id,x,y")
        return [(row[0].strip(), float(row[1]), float(row[2])) for row in reader if row and row[0].strip()]
