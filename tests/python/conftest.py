"""Fixtures of the Python client tests: a real relayplan-server on a loopback
port (started once per session, stopped by its PID), and paths.

Environment (set by ctest, tests/python/CMakeLists.txt):
  RELAYPLAN_SERVER_BINARY  relayplan-server
  RELAYCTL_BINARY          relayctl
  RELAYPLAN_SOURCE_DIR     the repository top
"""
import os
import subprocess
import sys
import tempfile

import pytest

SOURCE_DIR = os.environ.get("RELAYPLAN_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "testing"))
from port_file import read_port  # noqa: E402
EXAMPLES = os.path.join(SOURCE_DIR, "examples")


class Server:
    def __init__(self, *flags):
        self.work = tempfile.TemporaryDirectory(prefix="relayplan-pytest-")
        port_file = os.path.join(self.work.name, "port")
        http_port_file = os.path.join(self.work.name, "http_port")
        metrics_port_file = os.path.join(self.work.name, "metrics_port")
        self.log_path = os.path.join(self.work.name, "server.log")
        self.log = open(self.log_path, "w")
        self.process = subprocess.Popen(
            [os.environ["RELAYPLAN_SERVER_BINARY"], "--listen=127.0.0.1:0", f"--port_file={port_file}",
             "--http_listen=127.0.0.1:0", f"--http_port_file={http_port_file}", "--metrics_listen=127.0.0.1:0",
             f"--metrics_port_file={metrics_port_file}", "--drain_delay_s=0",
             "--drain_grace_s=2", *flags], stdout=self.log, stderr=self.log)
        try:
            self.port = read_port(port_file, self.process)
            self.http_port = read_port(http_port_file, self.process)
            self.metrics_port = read_port(metrics_port_file, self.process)
        except RuntimeError:
            self.stop()
            raise
        self.target = f"127.0.0.1:{self.port}"

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()

    def log_text(self):
        with open(self.log_path) as f:
            return f.read()


@pytest.fixture(scope="session")
def server():
    running = Server()
    yield running
    running.stop()


@pytest.fixture()
def fresh_server():
    """A server of this test alone (an empty map cache)."""
    running = Server()
    yield running
    running.stop()


@pytest.fixture(scope="session")
def office_map():
    return os.path.join(EXAMPLES, "maps", "office.yaml")


@pytest.fixture(scope="session")
def office_goals():
    import relayplan
    return relayplan.read_points_csv(os.path.join(EXAMPLES, "data", "office_goals.csv"))
