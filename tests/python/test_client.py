"""relayplan.Client against a real relayplan-server on a loopback port: the
digest handshake, typed calls, decoded errors, deadlines and retries."""
import socket

import grpc
import pytest

import relayplan
from relayplan import errors
from relayplan.client import HandshakeInfo

BS = (22.9, 32.9)  # the office map's "centre"


def test_health(server):
    with relayplan.Client(server.target) as client:
        assert client.health() == "SERVING"
        assert client.health("relayplan.v1.DeploymentPlanner") == "SERVING"
        assert client.health("no.such.Service") == "SERVICE_UNKNOWN"


def test_plan_default_scenario_with_handshake(fresh_server, office_map, office_goals):
    grid = relayplan.load_map(office_map)
    with relayplan.Client(fresh_server.target) as client:
        first = client.plan(grid, BS, office_goals, robots=20, strategy="C1")
        handshake = client.last_handshake
        assert handshake.digest == relayplan.grid_digest(grid)
        assert handshake.sent_grid and handshake.attempts == 2  # digest, MAP_NOT_CACHED, grid
        second = client.plan(grid, BS, office_goals, robots=20, strategy="C1")
        assert client.last_handshake == HandshakeInfo(digest=handshake.digest, sent_grid=False, attempts=1)
    assert first.plan == second.plan  # a function of the request
    plan = first.plan
    assert first.chosen_strategy == relayplan.common_pb2.STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS
    assert not first.automatic
    assert plan.map_digest == handshake.digest
    assert len(plan.robots) == 20
    assert len(plan.services) + len(plan.unserved) == 200
    assert len(plan.services) > 150
    starts = [service.start_s for service in plan.services]
    assert starts == sorted(starts)
    assert plan.mission_time_s == pytest.approx(max(service.end_s for service in plan.services))
    assert plan.mission_time_s >= plan.lower_bound_s > 0
    served = {service.goal_id for service in plan.services}
    assert served <= {goal_id for goal_id, _, _ in office_goals}


def test_plan_auto_by_path_and_digest(server, office_map, office_goals):
    with relayplan.Client(server.target) as client:
        response = client.plan(office_map, BS, office_goals[:40], robots=10)  # a path; AUTO
        assert response.automatic
        assert relayplan.strategy_short_name(response.chosen_strategy) in {f"S{k}" for k in range(1, 9)} | {
            f"C{k}" for k in range(1, 10)} | {"LS"}
        assert len(response.runners_up) == 35  # 17 strategies and LS in both modes, less the chosen
        digest = client.last_handshake.digest
        by_digest = client.plan(digest, BS, office_goals[:40], robots=10)  # the server holds the grid now
        assert by_digest.plan == response.plan
        assert client.last_handshake.attempts == 1 and not client.last_handshake.sent_grid


def test_digest_only_unknown_map_is_map_not_cached(server):
    with relayplan.Client(server.target) as client:
        with pytest.raises(errors.MapNotCachedError) as raised:
            client.plan("ab" * 32, BS, [(1.0, 1.0)], robots=1, strategy="S1")
    assert raised.value.code == "FAILED_PRECONDITION"
    assert raised.value.reason == "MAP_NOT_CACHED"
    assert raised.value.domain == "relayplan.dev"


def test_bad_request_names_every_field(server, office_map):
    with relayplan.Client(server.target) as client:
        with pytest.raises(relayplan.InvalidArgumentError) as raised:
            client.plan(office_map, BS, [(10.0, 10.0)], robots=[], strategy="C1", speed_mps=-1.0)
    error = raised.value
    assert error.code == "INVALID_ARGUMENT"
    assert "robots" in error.fields and "speed_mps" in error.fields
    assert error.reason == "INVALID_ARGUMENT"
    assert "speed_mps" in str(error)


def test_unknown_strategy_is_refused_before_sending():
    with pytest.raises(relayplan.InvalidArgumentError) as raised:
        relayplan.strategy_value("C10")
    assert raised.value.fields == ["strategy"]
    assert relayplan.strategy_value("auto") == 1
    assert relayplan.strategy_value("s1") == 2 and relayplan.strategy_value("C9") == 18
    assert relayplan.strategy_value("STRATEGY_C4_DISTANCE_LEVEL_LOWEST_CHAINS") == 13
    assert relayplan.strategy_value("ls") == 19 and relayplan.strategy_short_name(19) == "LS"


def test_deadline_exceeded(server, office_map, office_goals):
    with relayplan.Client(server.target) as client:
        with pytest.raises(relayplan.DeadlineExceededError):
            client.plan(office_map, BS, office_goals, robots=20, deadline_s=0.002)  # AUTO


def test_unavailable_after_retries():
    with socket.socket() as probe:  # a port nobody listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    with relayplan.Client(f"127.0.0.1:{port}", max_attempts=3, initial_backoff_s=0.01, deadline_s=10) as client:
        with pytest.raises(relayplan.UnavailableError):
            client.plan("ab" * 32, BS, [(1.0, 1.0)], robots=1)
        assert client.last_handshake.attempts == 3


class FakeRpcError(grpc.RpcError):
    def __init__(self, code, message, status=None):
        self._code, self._message, self._status = code, message, status

    def code(self):
        return self._code

    def details(self):
        return self._message

    def trailing_metadata(self):
        return (("grpc-status-details-bin", self._status.SerializeToString()),) if self._status else ()


def resource_exhausted(delay_s):
    from relayplan._protos import error_details_pb2, status_pb2
    status = status_pb2.Status(code=8, message="saturated")
    retry = error_details_pb2.RetryInfo()
    retry.retry_delay.FromMilliseconds(int(delay_s * 1000))
    status.details.add().Pack(retry)
    return FakeRpcError(grpc.StatusCode.RESOURCE_EXHAUSTED, "saturated", status)


def test_retry_honours_retry_info(monkeypatch):
    sleeps = []
    monkeypatch.setattr("relayplan.client.time.sleep", sleeps.append)
    outcomes = [resource_exhausted(0.25), resource_exhausted(0.5), "ok"]

    def method(request, timeout, metadata):
        outcome = outcomes.pop(0)
        if outcome != "ok":
            raise outcome
        return outcome

    client = relayplan.Client("127.0.0.1:1", max_attempts=4)
    request = relayplan.planner_service_pb2.PlanDeploymentRequest()
    request.map.digest = "cd" * 32
    assert client._call(method, request, deadline_s=30) == "ok"
    assert sleeps == [0.25, 0.5]
    assert client.last_handshake.attempts == 3
    client.close()


def test_retry_gives_up_after_max_attempts(monkeypatch):
    monkeypatch.setattr("relayplan.client.time.sleep", lambda seconds: None)
    client = relayplan.Client("127.0.0.1:1", max_attempts=2)
    request = relayplan.planner_service_pb2.PlanDeploymentRequest()
    request.map.digest = "cd" * 32

    def method(request, timeout, metadata):
        raise resource_exhausted(0.1)

    with pytest.raises(relayplan.ResourceExhaustedError) as raised:
        client._call(method, request, deadline_s=30)
    assert raised.value.retry_delay_s == pytest.approx(0.1)
    assert client.last_handshake.attempts == 2
    client.close()


def test_other_errors_are_not_retried(monkeypatch):
    calls = []

    def method(request, timeout, metadata):
        calls.append(metadata)
        raise FakeRpcError(grpc.StatusCode.INTERNAL, "bug")

    client = relayplan.Client("127.0.0.1:1", max_attempts=4)
    request = relayplan.planner_service_pb2.PlanDeploymentRequest()
    request.map.digest = "cd" * 32
    with pytest.raises(relayplan.RelayplanError) as raised:
        client._call(method, request, deadline_s=30)
    assert raised.value.code == "INTERNAL" and len(calls) == 1
    assert calls[0] == (("x-map-digest", "cd" * 32),)
    client.close()
