"""relayplan: the Python client of the relayplan planning service.

    import relayplan
    with relayplan.Client("127.0.0.1:50051") as client:
        response = client.plan("office.yaml", base_station=(22.9, 32.9),
                               goals=[(10.0, 12.0), (30.0, 50.0)], robots=20)
        print(response.plan.mission_time_s)

See client.py (Client, the handshake, retries), maps.py (map loaders and the
digest) and errors.py (RelayplanError and its details).
"""
from relayplan._protos import common_pb2, grid_pb2, order_pb2, plan_pb2, planner_service_pb2, relay_tree_pb2
from relayplan.client import Client, HandshakeInfo, map_ref, read_points_csv, strategy_short_name, strategy_value
from relayplan.errors import (DeadlineExceededError, FieldViolation, InvalidArgumentError, MapNotCachedError,
                              RelayplanError, ResourceExhaustedError, UnavailableError)
from relayplan.maps import grid_digest, load_map

__version__ = "0.1.0"

__all__ = [
    "Client", "HandshakeInfo", "map_ref", "read_points_csv", "strategy_value", "strategy_short_name",
    "RelayplanError", "InvalidArgumentError", "MapNotCachedError", "ResourceExhaustedError",
    "DeadlineExceededError", "UnavailableError", "FieldViolation", "grid_digest", "load_map",
    "common_pb2", "grid_pb2", "order_pb2", "plan_pb2", "planner_service_pb2", "relay_tree_pb2",
]
