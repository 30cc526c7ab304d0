"""Imports the generated stubs.

google.api and google.rpc come from googleapis-common-protos when it is
installed; otherwise from the copies generate_stubs.py put in _googleapis/
(Debian 12 packages no googleapis-common-protos). That folder holds only a
`google` namespace portion, so appending it to sys.path adds google.api and
google.rpc and nothing else.
"""
import os
import sys

try:
    from google.rpc import error_details_pb2, status_pb2  # noqa: F401
    from google.api import annotations_pb2  # noqa: F401
except ImportError:
    _bundled = os.path.join(os.path.dirname(__file__), "_googleapis")
    if not os.path.isdir(os.path.join(_bundled, "google")):
        raise ImportError("relayplan: generated stubs missing; install the package with pip "
                          "(it runs generate_stubs.py) or run client/python/generate_stubs.py")
    if _bundled not in sys.path:
        sys.path.append(_bundled)
    from google.rpc import error_details_pb2, status_pb2  # noqa: F401
    from google.api import annotations_pb2  # noqa: F401

from relayplan.v1 import common_pb2, grid_pb2, order_pb2, plan_pb2, relay_tree_pb2  # noqa: E402,F401
from relayplan.v1 import planner_service_pb2, planner_service_pb2_grpc  # noqa: E402,F401
