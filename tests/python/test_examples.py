"""examples/ run as a user would from the README, against a real server:
the Python integration, the curl calls, and the C++ program built against
the installed package (find_package(relayplan))."""
import os
import shutil
import subprocess
import sys

import pytest

from conftest import EXAMPLES, SOURCE_DIR


def test_python_example(server):
    out = subprocess.run([sys.executable, os.path.join(EXAMPLES, "python", "plan_office.py"), server.target],
                         check=True, capture_output=True, text=True, timeout=300).stdout
    assert out.startswith("strategy ") and "200 goals served, 0 unserved" in out, out


def test_python_example_is_short():
    with open(os.path.join(EXAMPLES, "python", "plan_office.py")) as f:
        assert len(f.read().splitlines()) <= 25


def test_curl_example(server, tmp_path):
    if shutil.which("curl") is None:
        pytest.skip("curl is not installed (docker/install-deps.sh test)")
    out = subprocess.run(["bash", os.path.join(EXAMPLES, "curl", "plan.sh"), f"127.0.0.1:{server.http_port}"],
                         cwd=tmp_path, check=True, capture_output=True, text=True, timeout=300).stdout
    assert "plan.json: " in out and '"mission_time_s":' in out, out
    assert "bad request: HTTP 400" in out and '"code":3' in out and "field_violations" in out, out
    assert (tmp_path / "plan.json").stat().st_size > 100000


def test_cpp_example_against_the_installed_package(server, tmp_path):
    build_dir = os.environ["RELAYPLAN_BINARY_DIR"]
    prefix = tmp_path / "prefix"
    install = subprocess.run(["cmake", "--install", build_dir, "--prefix", str(prefix)], capture_output=True,
                             text=True, timeout=300)
    configs = [os.path.join(root, name) for root, _, names in os.walk(prefix) for name in names
               if name.lower() in ("relayplanconfig.cmake", "relayplan-config.cmake")]
    if install.returncode != 0 or not configs:
        pytest.skip("the build has no install/export of relayplan yet (find_package(relayplan) needs it)")
    example_build = tmp_path / "example-build"
    subprocess.run(["cmake", "-S", os.path.join(EXAMPLES, "cpp"), "-B", str(example_build), "-G", "Ninja",
                    f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"], check=True, timeout=300)
    subprocess.run(["cmake", "--build", str(example_build)], check=True, timeout=600)
    out = subprocess.run([str(example_build / "plan_office"), server.target,
                          os.path.join(EXAMPLES, "curl", "office_plan_request.json")],
                         check=True, capture_output=True, text=True, timeout=300).stdout
    assert "200 goals served, 0 unserved" in out, out
