#!/usr/bin/python3
"""PlanDeployment on the default scenario (200 goals seed 1, 20 robots, C1,
warm) from three clients against ONE relayplan-server on 127.0.0.1, in the
same run: the C++ gRPC client and HTTP/JSON (client_benchmark, Google
Benchmark) and the Python client (relayplan.Client, timed here). Prints the
medians and the ratios to the C++ client (issue 13's targets: Python <= 1.3x,
HTTP <= 1.5x). Reports; asserts nothing about time.

usage: compare_clients.py BUILD_DIR [--repetitions N] [--iterations K] [--min_time S]
  BUILD_DIR holds server/relayplan-server, tests/benchmark/client/client_benchmark
  and python-site/ (ctest's python_package_install).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "testing"))
from port_file import read_port  # noqa: E402


def python_medians(target, repetitions, iterations):
    import relayplan
    grid = relayplan.load_map(os.path.join(SOURCE, "examples", "maps", "office.yaml"))
    goals = relayplan.read_points_csv(os.path.join(SOURCE, "examples", "data", "office_goals.csv"))
    bs = (22.9, 32.9)
    robots = [(f"r{k}", *bs) for k in range(20)]
    with relayplan.Client(target) as client:
        request = client.plan_request(grid, bs, goals, robots, "C1", comm_range_m=10.0, speed_mps=0.2)
        mission = client.plan_deployment(request).plan.mission_time_s  # warm
        means = []
        for _ in range(repetitions):
            start = time.perf_counter()
            for _ in range(iterations):
                client.plan_deployment(request)
            means.append((time.perf_counter() - start) / iterations * 1000)
    return means, mission


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build_dir")
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--iterations", type=int, default=20, help="Python calls per repetition")
    parser.add_argument("--min_time", type=float, default=2.0, help="seconds per C++ benchmark (Benchmark 1.7)")
    args = parser.parse_args()
    build = os.path.abspath(args.build_dir)
    sys.path.insert(0, os.path.join(build, "python-site"))
    with tempfile.TemporaryDirectory(prefix="relayplan-compare-") as work:
        log = open(os.path.join(work, "server.log"), "w")
        server = subprocess.Popen(
            [os.path.join(build, "server", "relayplan-server"), "--listen=127.0.0.1:0",
             f"--port_file={work}/port", "--http_listen=127.0.0.1:0", f"--http_port_file={work}/http_port"],
            stdout=log, stderr=log)
        try:
            try:
                port = read_port(f"{work}/port", server)
                http_port = read_port(f"{work}/http_port", server)
            except RuntimeError as error:
                raise SystemExit(str(error))
            target = f"127.0.0.1:{port}"
            rounds = {"cpp": [], "http": [], "python": []}
            missions = set()
            # Alternate C++ / Python per repetition so that the machine's load
            # drifts over all of them alike.
            for _ in range(args.repetitions):
                out = subprocess.run(
                    [os.path.join(build, "tests", "benchmark", "client", "client_benchmark"),
                     "--benchmark_format=json", f"--benchmark_min_time={args.min_time}"],
                    env={**os.environ, "RELAYPLAN_BENCH_TARGET": target, "RELAYPLAN_BENCH_HTTP_PORT": str(http_port)},
                    check=True, capture_output=True, text=True).stdout
                for bench in json.loads(out)["benchmarks"]:
                    key = "cpp" if bench["name"].startswith("BM_CppGrpc") else "http"
                    rounds[key].append(bench["real_time"])
                    missions.add(round(bench["mission_time_s"], 6))
                means, mission = python_medians(target, 1, args.iterations)
                rounds["python"] += means
                missions.add(round(mission, 6))
        finally:
            server.terminate()
            server.wait(timeout=30)
    cpp = statistics.median(rounds["cpp"])
    print(f"PlanDeployment, default scenario (200 goals, 20 robots, C1, warm), {args.repetitions} repetitions "
          f"x {args.iterations} calls, one server, medians:")
    for key, label in (("cpp", "C++ gRPC client"), ("python", "Python client"), ("http", "HTTP/JSON")):
        median = statistics.median(rounds[key])
        values = ", ".join(f"{v:.1f}" for v in rounds[key])
        print(f"  {label:16s} {median:7.1f} ms  ({values})  ratio {median / cpp:.2f}")
    print(f"  mission times seen: {sorted(missions)} (one value: the same plan from every client)")


if __name__ == "__main__":
    main()
