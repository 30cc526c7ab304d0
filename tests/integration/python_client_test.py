#!/usr/bin/python3
"""A non-C++ client of relayplan-server: Debian's python3-grpcio.

Generates Python stubs from proto/ (and grpc.health.v1 from Debian's
grpc-proto) into a temporary folder, starts the server binary on
127.0.0.1:0 with a port file, calls health and PlanDeployment on a small
generated map, checks a bad request's code, and stops the one process it
started. Exit 0 on success, 77 (skipped) when grpcio or grpc_tools is missing.

usage: python_client_test.py SERVER_BINARY PROTO_DIR
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "testing"))
from port_file import read_port  # noqa: E402

SKIP = 77


def main():
    server_binary, proto_dir = sys.argv[1], sys.argv[2]
    try:
        import grpc  # noqa: F401
        from grpc_tools import protoc
    except ImportError as error:
        print(f"SKIP: /usr/bin/python3 lacks grpc ({error}); install python3-grpcio python3-grpc-tools "
              "(docker/install-deps.sh test profile)")
        return SKIP

    import importlib.resources
    with tempfile.TemporaryDirectory(prefix="relayplan-py-") as work:
        stubs = os.path.join(work, "stubs")  # not named grpc/: it would shadow grpcio
        os.mkdir(stubs)
        well_known = str(importlib.resources.files("grpc_tools") / "_proto")
        protos = [os.path.join("relayplan/v1", name) for name in sorted(os.listdir(os.path.join(proto_dir, "relayplan/v1")))
                  if name.endswith(".proto")]
        googleapis = "/usr/share/gocode/src/github.com/gogo/googleapis"  # google/api/annotations.proto
        if protoc.main(["protoc", f"-I{proto_dir}", f"-I{googleapis}", f"-I{well_known}", f"--python_out={stubs}",
                        f"--grpc_python_out={stubs}"] + protos) != 0:
            print("FAIL: protoc on proto/")
            return 1
        if protoc.main(["protoc", f"-I{googleapis}", f"-I{well_known}", f"--python_out={stubs}",
                        "google/api/http.proto", "google/api/annotations.proto"]) != 0:
            print("FAIL: protoc on google/api")
            return 1
        health_dir = "/usr/share/grpc-proto/grpc/health/v1"
        if protoc.main(["protoc", f"-I{health_dir}", f"--python_out={stubs}", f"--grpc_python_out={stubs}",
                        os.path.join(health_dir, "health.proto")]) != 0:
            print("FAIL: protoc on health.proto")
            return 1
        sys.path.insert(0, stubs)
        import grpc
        import health_pb2
        import health_pb2_grpc
        from relayplan.v1 import grid_pb2, plan_pb2, planner_service_pb2, planner_service_pb2_grpc, relay_tree_pb2
        from relayplan.v1 import common_pb2

        port_file = os.path.join(work, "port")
        log = open(os.path.join(work, "server.log"), "w")
        server = subprocess.Popen([server_binary, "--listen=127.0.0.1:0", f"--port_file={port_file}"],
                                  stderr=log, stdout=log)
        try:
            try:
                port = read_port(port_file, server, seconds=20)
            except RuntimeError as error:
                print(f"FAIL: the server did not start: {error}")
                return 1
            channel = grpc.insecure_channel(f"127.0.0.1:{port}")
            health = health_pb2_grpc.HealthStub(channel)
            status = health.Check(health_pb2.HealthCheckRequest(service=""), timeout=10).status
            assert status == health_pb2.HealthCheckResponse.SERVING, status

            # A 40 x 30 map at 0.2 m with a wall across the middle and a door.
            width, height = 40, 30
            cells = bytearray(width * height)
            for y in range(height):
                if y not in (13, 14, 15):
                    cells[y * width + 20] = 100
            request = planner_service_pb2.PlanDeploymentRequest(
                map=grid_pb2.MapRef(grid=grid_pb2.OccupancyGrid(width=width, height=height, resolution_m=0.2,
                                                                 data=bytes(cells))),
                base_station=grid_pb2.Point2(x=0.5, y=0.5),
                goals=[relay_tree_pb2.Goal(id=f"g{i}", position=grid_pb2.Point2(x=x, y=y))
                       for i, (x, y) in enumerate([(7.5, 5.5), (6.1, 0.7), (2.3, 5.1), (7.7, 1.1)])],
                robots=[plan_pb2.Robot(id=f"r{i}", start_position=grid_pb2.Point2(x=0.5, y=0.5)) for i in range(4)],
                strategy=common_pb2.STRATEGY_AUTO,
                comm_range_m=3.0)
            planner = planner_service_pb2_grpc.DeploymentPlannerStub(channel)
            response = planner.PlanDeployment(request, timeout=60)
            plan = response.plan
            assert response.automatic and response.chosen_strategy != common_pb2.STRATEGY_AUTO
            assert len(plan.services) + len(plan.unserved) == 4, plan
            assert len(plan.services) > 0 and plan.mission_time_s > 0, plan
            assert len(plan.robots) == 4
            assert any(stage.stage == "relay_tree" for stage in response.metrics.stages)

            bad = planner_service_pb2.PlanDeploymentRequest()
            bad.CopyFrom(request)
            bad.comm_range_m = -1
            try:
                planner.PlanDeployment(bad, timeout=10)
                print("FAIL: a negative range was accepted")
                return 1
            except grpc.RpcError as error:
                assert error.code() == grpc.StatusCode.INVALID_ARGUMENT, error
                assert "comm_range_m" in error.details(), error.details()
            print(f"OK: python client: health SERVING, plan with {len(plan.services)} services, "
                  f"mission {plan.mission_time_s:.1f} s, strategy "
                  f"{common_pb2.Strategy.Name(response.chosen_strategy)}")
            return 0
        finally:
            server.terminate()  # the process this script started, by its handle
            try:
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait()
            log.close()


if __name__ == "__main__":
    sys.exit(main())
