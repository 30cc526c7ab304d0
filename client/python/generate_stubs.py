#!/usr/bin/python3
"""Generates the relayplan Python stubs from the repository's proto/ folder.

Writes into OUT (a folder that holds the `relayplan` package):
  relayplan/v1/*_pb2.py, planner_service_pb2_grpc.py   relayplan.v1 (proto/)
  relayplan/_googleapis/google/{api,rpc}/*_pb2.py      google.api (http
      annotations) and google.rpc (status, error details), used only when
      googleapis-common-protos is not installed (see relayplan/_protos.py)

Uses grpc_tools.protoc (Debian python3-grpc-tools). The googleapis protos
come from Debian's golang-github-gogo-googleapis-dev unless
RELAYPLAN_GOOGLEAPIS_DIR names another folder.

usage: generate_stubs.py PROTO_DIR OUT
"""
import importlib.resources
import os
import sys

GOOGLEAPIS_DIRS = [
    os.environ.get("RELAYPLAN_GOOGLEAPIS_DIR", ""),
    "/usr/share/gocode/src/github.com/gogo/googleapis",
    "/usr/include",
]
GOOGLE_PROTOS = [
    "google/api/http.proto",
    "google/api/annotations.proto",
    "google/rpc/status.proto",
    "google/rpc/error_details.proto",
]


def find_googleapis():
    for folder in GOOGLEAPIS_DIRS:
        if folder and os.path.exists(os.path.join(folder, "google/api/annotations.proto")):
            return folder
    raise SystemExit("generate_stubs: google/api/annotations.proto not found; install "
                     "golang-github-gogo-googleapis-dev or set RELAYPLAN_GOOGLEAPIS_DIR")


def run_protoc(arguments):
    from grpc_tools import protoc
    well_known = str(importlib.resources.files("grpc_tools") / "_proto")
    command = ["protoc", f"-I{well_known}"] + arguments
    if protoc.main(command) != 0:
        raise SystemExit("generate_stubs: protoc failed: " + " ".join(command))


def generate(proto_dir, out):
    proto_dir = os.path.abspath(proto_dir)
    googleapis = find_googleapis()
    v1_dir = os.path.join(proto_dir, "relayplan", "v1")
    protos = sorted(os.path.join("relayplan/v1", name) for name in os.listdir(v1_dir) if name.endswith(".proto"))
    package_out = os.path.join(out, "relayplan")
    os.makedirs(os.path.join(package_out, "v1"), exist_ok=True)
    run_protoc([f"-I{proto_dir}", f"-I{googleapis}", f"--python_out={out}", f"--grpc_python_out={out}"] + protos)
    with open(os.path.join(package_out, "v1", "__init__.py"), "w") as init:
        init.write('"""Generated from proto/relayplan/v1 by generate_stubs.py."""\n')
    google_out = os.path.join(package_out, "_googleapis")
    os.makedirs(google_out, exist_ok=True)
    run_protoc([f"-I{googleapis}", f"--python_out={google_out}"] + GOOGLE_PROTOS)
    # google/ stays a namespace portion (no __init__.py) so that it merges
    # with protobuf's google package; api/ and rpc/ get one.
    for sub in ("api", "rpc"):
        with open(os.path.join(google_out, "google", sub, "__init__.py"), "w") as init:
            init.write("")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    generate(sys.argv[1], sys.argv[2])
