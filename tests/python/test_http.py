"""The HTTP/JSON endpoint (relayplan-server --http_listen) against a real
server: the four routes, the same answers as gRPC, errors as
google.rpc.Status JSON, deadlines, limits, request ids, logs and metrics,
and the OpenAPI description (current, and what the live endpoint does)."""
import base64
import http.client
import json
import os
import re
import subprocess
import sys
import urllib.request

import pytest

import relayplan
from conftest import SOURCE_DIR, Server
from google.protobuf import json_format

OPENAPI = os.path.join(SOURCE_DIR, "proto", "openapi", "planner_service.openapi.json")
BS = {"x": 22.9, "y": 32.9}


def post(port, path, body, headers=None, raw=None):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    payload = raw if raw is not None else json.dumps(body).encode()
    connection.request("POST", path, body=payload, headers={"Content-Type": "application/json", **(headers or {})})
    response = connection.getresponse()
    data = response.read()
    connection.close()
    return response.status, dict(response.getheaders()), json.loads(data) if data else None


def violations(error):
    """The field paths of an error's BadRequest detail."""
    for detail in error.get("details", []):
        if detail["@type"] == "type.googleapis.com/google.rpc.BadRequest":
            return [v["field"] for v in detail["field_violations"]]
    return []


def grid_json(grid):
    return {"width": grid.width, "height": grid.height, "resolution_m": grid.resolution_m,
            "data": base64.b64encode(grid.data).decode()}


@pytest.fixture(scope="module")
def office(office_map, office_goals):
    grid = relayplan.load_map(office_map)
    goals = [{"id": goal_id, "position": {"x": x, "y": y}} for goal_id, x, y in office_goals]
    robots = [{"id": f"r{k}", "start_position": BS} for k in range(20)]
    return grid, goals, robots


def check_schema(value, schema, spec, where="$"):
    """A small validator for the subset of OpenAPI the generator writes."""
    if "$ref" in schema:
        schema = spec["components"]["schemas"][schema["$ref"].split("/")[-1]]
    kind = schema.get("type")
    if kind == "object":
        assert isinstance(value, dict), where
        properties = schema.get("properties", {})
        extra = schema.get("additionalProperties", True)
        for key, item in value.items():
            if key in properties:
                check_schema(item, properties[key], spec, f"{where}.{key}")
            elif isinstance(extra, dict):
                check_schema(item, extra, spec, f"{where}.{key}")
            else:
                assert extra is True, f"{where}.{key} is not in the schema"
    elif kind == "array":
        assert isinstance(value, list), where
        for index, item in enumerate(value):
            check_schema(item, schema["items"], spec, f"{where}[{index}]")
    elif kind == "number":
        assert isinstance(value, (int, float)) or value in ("NaN", "Infinity", "-Infinity"), where
    elif kind == "integer":
        assert isinstance(value, int), where
    elif kind == "boolean":
        assert isinstance(value, bool), where
    elif kind == "string":
        assert isinstance(value, str), where
        if "enum" in schema:
            assert value in schema["enum"], where


def test_openapi_is_current(tmp_path):
    out = tmp_path / "openapi.json"
    subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "proto", "openapi", "generate_openapi.py"), str(out)],
                   check=True)
    with open(OPENAPI) as f:
        assert json.load(f) == json.loads(out.read_text()), "run proto/openapi/generate_openapi.py"


def test_plan_over_http_equals_grpc(server, office):
    grid, goals, robots = office
    body = {"map": {"grid": grid_json(grid)}, "base_station": BS, "goals": goals, "robots": robots,
            "strategy": "STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS"}
    status, headers, answer = post(server.http_port, "/v1/planDeployment", body)
    assert status == 200, answer
    assert headers["Content-Type"] == "application/json"
    assert answer["chosen_strategy"] == "STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS"
    with relayplan.Client(server.target) as client:
        by_grpc = client.plan(grid, (BS["x"], BS["y"]), [(g["id"], g["position"]["x"], g["position"]["y"]) for g in goals],
                              [(r["id"], BS["x"], BS["y"]) for r in robots], strategy="C1")
    by_http = relayplan.planner_service_pb2.PlanDeploymentResponse()
    json_format.ParseDict(answer, by_http)
    assert by_http.plan == by_grpc.plan and by_http.tree == by_grpc.tree
    # The digest alone now works (the grid is cached), lowerCamel names too.
    digest = relayplan.grid_digest(grid)
    status, _, again = post(server.http_port, "/v1/planDeployment",
                            {"map": {"digest": digest}, "baseStation": BS, "goals": goals, "robots": robots,
                             "strategy": "STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS"})
    assert status == 200 and again["plan"] == answer["plan"]


def test_stepwise_routes(server, office):
    grid, goals, robots = office
    ref = {"grid": grid_json(grid)}
    status, _, tree = post(server.http_port, "/v1/computeRelayTree",
                           {"map": ref, "base_station": BS, "goals": goals[:30]})
    assert status == 200, tree
    status, _, order = post(server.http_port, "/v1/orderClusters",
                            {"map": ref, "tree": tree["tree"], "robots": robots, "strategy": "STRATEGY_S1_CLUSTER_DISTANCE"})
    assert status == 200, order
    status, _, allocated = post(server.http_port, "/v1/allocate",
                                {"map": ref, "tree": order["tree"], "order": order["order"], "robots": robots})
    assert status == 200, allocated
    assert len(allocated["plan"]["services"]) + len(allocated["plan"]["unserved"]) == 30


def test_errors_are_rpc_status_json(server):
    status, _, error = post(server.http_port, "/v1/planDeployment",
                            {"map": {"digest": "ab" * 32}, "base_station": BS, "goals": [{"position": BS}],
                             "robots": [], "speed_mps": -1})
    assert status == 400
    assert error["code"] == 3
    types = {detail["@type"] for detail in error["details"]}
    assert "type.googleapis.com/google.rpc.BadRequest" in types
    bad = next(d for d in error["details"] if d["@type"].endswith("BadRequest"))
    fields = [v["field"] for v in bad["field_violations"]]
    assert "robots" in fields and "speed_mps" in fields
    # The same call decoded as the Python client's exception.
    rpc_status = relayplan._protos.status_pb2.Status()
    json_format.ParseDict(error, rpc_status)
    decoded = relayplan.errors.from_rpc_status("INVALID_ARGUMENT", rpc_status.message, rpc_status)
    assert "speed_mps" in decoded.fields
    # Unknown digest: FAILED_PRECONDITION / MAP_NOT_CACHED.
    status, _, error = post(server.http_port, "/v1/computeRelayTree",
                            {"map": {"digest": "cd" * 32}, "base_station": BS, "goals": [{"position": BS}]})
    assert status == 400 and error["code"] == 9
    assert error["details"][0]["reason"] == "MAP_NOT_CACHED"


def test_bad_bodies_routes_and_verbs(server):
    status, _, error = post(server.http_port, "/v1/planDeployment", None, raw=b'{"map": ')
    assert status == 400 and error["code"] == 3
    assert violations(error) == ["body"]
    status, _, error = post(server.http_port, "/v1/planDeployment", {"no_such_field": 1})
    assert status == 400 and "no_such_field" in error["message"]
    status, _, error = post(server.http_port, "/v1/nothing", {})
    assert status == 404 and error["code"] == 5


def test_get_is_405(server):
    connection = http.client.HTTPConnection("127.0.0.1", server.http_port, timeout=30)
    connection.request("GET", "/v1/planDeployment")
    response = connection.getresponse()
    body = json.loads(response.read())
    connection.close()
    assert response.status == 405 and body["code"] == 12


def test_deadlines_header_and_query(server, office):
    grid, goals, robots = office
    body = {"map": {"grid": grid_json(grid)}, "base_station": BS, "goals": goals, "robots": robots}  # AUTO
    status, _, error = post(server.http_port, "/v1/planDeployment", body, headers={"grpc-timeout": "2m"})
    assert status == 504 and error["code"] == 4
    status, _, error = post(server.http_port, "/v1/planDeployment?timeout=0.002s", body)
    assert status == 504 and error["code"] == 4
    status, _, error = post(server.http_port, "/v1/planDeployment", body, headers={"grpc-timeout": "soon"})
    assert status == 400 and violations(error) == ["grpc-timeout"]
    status, _, error = post(server.http_port, "/v1/planDeployment?timeout=later", body)
    assert status == 400 and violations(error) == ["timeout"]


def test_message_limit_is_the_grpc_limit(office):
    grid, goals, robots = office
    small = Server("--max_message_bytes=4096")
    try:
        status, _, error = post(small.http_port, "/v1/planDeployment",
                                {"map": {"grid": grid_json(grid)}, "base_station": BS, "goals": goals,
                                 "robots": robots})
        assert status == 413 and error["code"] == 8  # the JSON body beyond 4 x the message limit
        assert "16384" in error["message"]
        # A body within the HTTP bound whose message is beyond --max_message_bytes.
        blank = relayplan.grid_pb2.OccupancyGrid(width=100, height=50, resolution_m=0.2, data=bytes(5000))
        status, _, error = post(small.http_port, "/v1/computeRelayTree",
                                {"map": {"grid": grid_json(blank)}, "base_station": {"x": 1, "y": 1},
                                 "goals": [{"position": {"x": 2, "y": 2}}]})
        assert status == 413 and error["code"] == 8
        assert "4096" in error["message"] and "LIMIT_EXCEEDED" in json.dumps(error)
    finally:
        small.stop()


def test_request_id_logs_and_metrics(fresh_server, office):
    grid, goals, robots = office
    body = {"map": {"grid": grid_json(grid)}, "base_station": BS, "goals": goals[:20], "robots": robots[:5],
            "strategy": "STRATEGY_S1_CLUSTER_DISTANCE"}
    status, headers, _ = post(fresh_server.http_port, "/v1/planDeployment", body, headers={"x-request-id": "http-test-7"})
    assert status == 200
    assert headers["x-request-id"] == "http-test-7"
    with urllib.request.urlopen(f"http://127.0.0.1:{fresh_server.metrics_port}/metrics", timeout=30) as response:
        metrics = response.read().decode()
    assert re.search(r'relayplan_rpc_requests_total\{[^}]*code="OK"[^}]*method="PlanDeployment"[^}]*\} 1', metrics) \
        or re.search(r'relayplan_rpc_requests_total\{[^}]*method="PlanDeployment"[^}]*code="OK"[^}]*\} 1', metrics)
    log = fresh_server.log_text()
    assert re.search(r'rpc.*method="PlanDeployment".*request_id="http-test-7".*code="OK"', log)
    assert re.search(r'http.*path="/v1/planDeployment".*status=200.*request_id="http-test-7"', log)


def test_live_endpoint_matches_openapi(server, office):
    with open(OPENAPI) as f:
        spec = json.load(f)
    grid, goals, robots = office
    assert set(spec["paths"]) == {"/v1/computeRelayTree", "/v1/orderClusters", "/v1/allocate", "/v1/planDeployment"}
    ref = {"grid": grid_json(grid)}
    bodies = {"/v1/computeRelayTree": {"map": ref, "base_station": BS, "goals": goals[:25]}}
    status, _, tree = post(server.http_port, "/v1/computeRelayTree", bodies["/v1/computeRelayTree"])
    bodies["/v1/orderClusters"] = {"map": ref, "tree": tree["tree"], "robots": robots,
                                   "strategy": "STRATEGY_C2_RELAY_LEVEL_MOST_CHAINS"}
    status, _, order = post(server.http_port, "/v1/orderClusters", bodies["/v1/orderClusters"])
    bodies["/v1/allocate"] = {"map": ref, "tree": order["tree"], "order": order["order"], "robots": robots}
    bodies["/v1/planDeployment"] = {"map": ref, "base_station": BS, "goals": goals[:25], "robots": robots}
    for path, operation in spec["paths"].items():
        post_spec = operation["post"]
        request_schema = post_spec["requestBody"]["content"]["application/json"]["schema"]
        check_schema(bodies[path], request_schema, spec, path + " request")
        status, _, answer = post(server.http_port, path, bodies[path])
        assert str(status) in post_spec["responses"], path
        assert status == 200, answer
        check_schema(answer, post_spec["responses"]["200"]["content"]["application/json"]["schema"], spec, path)
        status, _, error = post(server.http_port, path, {"map": {"digest": "ef" * 32}})
        assert str(status) in post_spec["responses"], (path, status)
        check_schema(error, post_spec["responses"]["400"]["content"]["application/json"]["schema"], spec, path)
