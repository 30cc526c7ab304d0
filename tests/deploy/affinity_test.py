#!/usr/bin/python3
"""Map-affinity test of deploy/nginx/local/nginx.conf (or deploy/haproxy/local.cfg)
against real servers.

Starts three relayplan-server processes on 127.0.0.1 (free ports, --port_file),
nginx from a scratch prefix (or haproxy) in front of them (the committed local
config with its ports replaced), and checks through the balancer that
  1. every call carrying the same x-map-digest lands on the same backend
     (the backend is identified by which server's JSON log holds the call's
     x-request-id), and the digests spread over more than one backend;
  2. after one backend is killed (SIGKILL, by its PID), every digest still gets
     its answer with no client-visible error, the survivors keep their digests,
     and the killed backend's digests move to survivors;
  3. calls without the header are spread over the backends (round robin).
The calls are raw (no generated stubs, so the API may evolve freely): an empty
relayplan.v1.DeploymentPlanner/ComputeRelayTree request, which every backend
answers with the same application status (a bad-input error), and
grpc.health.v1.Health/Check with an empty request (SERVING = b"\\x08\\x01").
A transport failure (UNAVAILABLE, a 502 turned UNKNOWN/INTERNAL by nginx) is
what the test rejects. Kills only the processes it started; bounded by --timeout.

Usage: affinity_test.py --server BIN (--nginx-conf FILE | --haproxy-conf FILE) [--timeout 50]
"""
import argparse
import hashlib
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid

import grpc

PLAN_METHOD = "/relayplan.v1.DeploymentPlanner/ComputeRelayTree"
HEALTH_METHOD = "/grpc.health.v1.Health/Check"
TRANSPORT_FAILURES = {grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.UNKNOWN, grpc.StatusCode.INTERNAL,
                      grpc.StatusCode.DEADLINE_EXCEEDED, grpc.StatusCode.CANCELLED,
                      grpc.StatusCode.UNIMPLEMENTED}


class Failure(Exception):
    pass


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(predicate, what, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    raise Failure(f"timed out waiting for {what}")


class Harness:
    def __init__(self, args):
        self.args = args
        self.dir = tempfile.mkdtemp(prefix="relayplan-affinity-")
        self.servers = []  # dicts: proc, port, log
        self.lb = None
        self.channel = None

    # --- processes --------------------------------------------------------
    def start_servers(self, count):
        for i in range(count):
            port_file = os.path.join(self.dir, f"server{i}.port")
            log_path = os.path.join(self.dir, f"server{i}.log")
            log = open(log_path, "wb")
            proc = subprocess.Popen(
                [self.args.server, "--listen=127.0.0.1:0", f"--port_file={port_file}", "--log_json",
                 "--drain_delay_s=0", "--drain_grace_s=1"],
                stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
            log.close()
            self.servers.append({"proc": proc, "port_file": port_file, "log": log_path, "port": None})
        for s in self.servers:
            wait_for(lambda: os.path.exists(s["port_file"]) or s["proc"].poll() is not None,
                     f"port file {s['port_file']}", 15)
            if s["proc"].poll() is not None:
                raise Failure(f"relayplan-server exited with {s['proc'].returncode}: {open(s['log']).read()[-2000:]}")
            s["port"] = int(open(s["port_file"]).read().strip())

    def start_balancer(self):
        """Starts nginx (--nginx-conf) or haproxy (--haproxy-conf) on a free port, backends replaced."""
        kind = "haproxy" if self.args.haproxy_conf else "nginx"
        conf_file = self.args.haproxy_conf or self.args.nginx_conf
        conf = open(conf_file).read()
        for template, s in zip(["50061", "50062", "50063"], self.servers):
            if f"127.0.0.1:{template} " not in conf:
                raise Failure(f"{conf_file} has no backend 127.0.0.1:{template}")
            conf = conf.replace(f"127.0.0.1:{template} ", f"127.0.0.1:{s['port']} ")
        listen = "listen 127.0.0.1:8080 http2;" if kind == "nginx" else "bind 127.0.0.1:8081 proto h2"
        if listen not in conf:
            raise Failure(f"{conf_file} has no '{listen}'")
        self.lb_port = free_port()
        conf = conf.replace(listen, listen.replace(listen.split()[1], f"127.0.0.1:{self.lb_port}"))
        prefix = os.path.join(self.dir, kind)
        os.makedirs(prefix)
        conf_path = os.path.join(prefix, os.path.basename(conf_file))
        with open(conf_path, "w") as f:
            f.write(conf)
        self.lb_log = os.path.join(self.dir, f"{kind}.stderr")
        if kind == "nginx":
            command = [self.args.nginx, "-p", prefix, "-e", "stderr", "-c", conf_path]
        else:
            command = [self.args.haproxy, "-db", "-f", conf_path]
        with open(self.lb_log, "wb") as log:
            self.lb = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                          cwd=prefix)

        def listening():
            if self.lb.poll() is not None:
                raise Failure(f"{kind} exited with {self.lb.returncode}: {open(self.lb_log).read()[-2000:]}")
            try:
                socket.create_connection(("127.0.0.1", self.lb_port), timeout=0.2).close()
                return True
            except OSError:
                return False
        wait_for(listening, f"{kind} to listen", 10)
        self.channel = grpc.insecure_channel(f"127.0.0.1:{self.lb_port}")
        return kind

    def stop(self):
        if self.channel is not None:
            self.channel.close()
        procs = ([self.lb] if self.lb else []) + [s["proc"] for s in self.servers]
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    # --- calls ------------------------------------------------------------
    def call(self, digest):
        """One raw ComputeRelayTree call through nginx; returns (request id, status code)."""
        request_id = "affinity-" + uuid.uuid4().hex
        metadata = [("x-request-id", request_id)]
        if digest is not None:
            metadata.append(("x-map-digest", digest))
        rpc = self.channel.unary_unary(PLAN_METHOD)  # bytes in, bytes out
        try:
            rpc(b"", metadata=metadata, timeout=5)
            code = grpc.StatusCode.OK
        except grpc.RpcError as e:
            code = e.code()
            if code in TRANSPORT_FAILURES:
                raise Failure(f"digest {digest}: client-visible failure {code.name}: {e.details()}")
        return request_id, code

    def health(self):
        rpc = self.channel.unary_unary(HEALTH_METHOD)
        return rpc(b"", timeout=5) == b"\x08\x01"

    def backend_of(self, request_ids):
        """Maps each request id to the index of the backend whose log holds it."""
        pattern = re.compile(r'"request_id":"(affinity-[0-9a-f]{32})"')
        found = {}

        def scan():
            for i, s in enumerate(self.servers):
                with open(s["log"], errors="replace") as f:
                    for line in f:
                        for rid in pattern.findall(line):
                            if rid in found and found[rid] != i:
                                raise Failure(f"request id {rid} logged by two backends")
                            found[rid] = i
            return all(r in found for r in request_ids)
        wait_for(scan, "the backends to log every request id", 5)
        return {r: found[r] for r in request_ids}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--nginx-conf")
    group.add_argument("--haproxy-conf")
    parser.add_argument("--nginx", default="nginx")
    parser.add_argument("--haproxy", default="haproxy")
    parser.add_argument("--timeout", type=float, default=50)
    parser.add_argument("--keep", action="store_true", help="keep the scratch folder (logs) for debugging")
    args = parser.parse_args()

    def on_alarm(signum, frame):
        raise Failure(f"test exceeded {args.timeout} s")
    signal.signal(signal.SIGALRM, on_alarm)
    signal.signal(signal.SIGTERM, lambda signum, frame: (_ for _ in ()).throw(Failure("terminated")))
    signal.setitimer(signal.ITIMER_REAL, args.timeout)

    h = Harness(args)
    started = time.monotonic()
    try:
        h.start_servers(3)
        kind = h.start_balancer()
        wait_for(lambda: h.health(), f"health SERVING through {kind}", 10)

        digests = [hashlib.sha256(f"relayplan-map-{i}".encode()).hexdigest() for i in range(13)]
        rounds = 4
        shuffler = random.Random(1)

        def schedule():
            # Every digest `rounds` times, in a shuffled order, so that a
            # balancer ignoring the header (round robin) cannot look affine.
            order = digests * rounds
            shuffler.shuffle(order)
            return order

        # 1. affinity
        calls = [(d, h.call(d)) for d in schedule()]
        codes = {code for _, (_, code) in calls}
        if len(codes) != 1:
            raise Failure(f"backends disagree on the answer to the same request: {sorted(c.name for c in codes)}")
        where = h.backend_of([rid for _, (rid, _) in calls])
        home = {}
        for d, (rid, _) in calls:
            home.setdefault(d, set()).add(where[rid])
        split = {d: b for d, b in home.items() if len(b) != 1}
        if split:
            raise Failure(f"digests reached more than one backend: {split}")
        home = {d: next(iter(b)) for d, b in home.items()}
        load = [sum(1 for b in home.values() if b == i) for i in range(3)]
        print(f"affinity: {len(digests)} digests x {rounds} calls, each digest on one backend; "
              f"digests per backend {load}; answer {next(iter(codes)).name}")
        if sum(1 for n in load if n) < 2:
            raise Failure(f"all digests hashed to one backend: {load}")

        # 2. failover: kill the backend holding the most digests
        victim = max(range(3), key=lambda i: load[i])
        proc = h.servers[victim]["proc"]
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)
        calls = [(d, h.call(d)) for d in schedule()]
        where = h.backend_of([rid for _, (rid, _) in calls])
        moved = {}
        for d, (rid, code) in calls:
            b = where[rid]
            if b == victim:
                raise Failure(f"a call reached the killed backend {victim}")
            if home[d] != victim and b != home[d]:
                raise Failure(f"digest {d[:8]} moved from live backend {home[d]} to {b}")
            if home[d] == victim:
                moved.setdefault(d, set()).add(b)
        unstable = {d: b for d, b in moved.items() if len(b) != 1}
        if unstable:
            raise Failure(f"moved digests do not stick to one survivor: {unstable}")
        print(f"failover: killed backend {victim} (pid {proc.pid}); {len(digests) * rounds} calls, no client-visible "
              f"error; {len(moved)} digests moved, each to one survivor; the others stayed")

        # 3. no header: round robin over the survivors
        calls = [h.call(None) for _ in range(12)]
        where = h.backend_of([rid for rid, _ in calls])
        used = sorted(set(where.values()))
        if len(used) < 2:
            raise Failure(f"calls without x-map-digest all went to backend {used}")
        print(f"no header: 12 calls spread over backends {used}")
        print(f"affinity_test ({kind}): OK in {time.monotonic() - started:.1f} s")
        return 0
    except Failure as e:
        print(f"affinity_test: FAIL: {e}", file=sys.stderr)
        for i, s in enumerate(h.servers):
            print(f"--- server {i} log tail ({s['log']})", file=sys.stderr)
            try:
                print(open(s["log"], errors="replace").read()[-1500:], file=sys.stderr)
            except OSError:
                pass
        return 1
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        h.stop()
        if args.keep:
            print(f"affinity_test: kept {h.dir}", file=sys.stderr)
        else:
            shutil.rmtree(h.dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
