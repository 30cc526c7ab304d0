"""The port a relayplan-server started with --listen=127.0.0.1:0 writes to its
--port_file (or --http_port_file, --metrics_port_file): shared by the pytest
fixtures (tests/python/conftest.py), tests/integration/python_client_test.py
and tests/benchmark/client/compare_clients.py.
"""
import time


def read_port(path, process, seconds=30):
    """The port written to `path`, once it is there.

    RuntimeError when `process` (the server's Popen) exits first or `seconds`
    pass without a port.
    """
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"relayplan-server exited (code {process.returncode}) before writing {path}")
        try:
            with open(path) as f:
                port = int(f.read().strip() or 0)
            if port:
                return port
        except (OSError, ValueError):
            pass
        time.sleep(0.02)
    raise RuntimeError(f"relayplan-server did not write {path} within {seconds} s")
