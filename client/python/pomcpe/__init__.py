"""The Python client of pomcpe-server, an online POMDP planning service.

    from pomcpe import PomcpeClient

    client = PomcpeClient("127.0.0.1:50051")
    session = client.create_session("long_hallway", "k1=1,k2=1", seed=1)
    plan = client.plan(session.session_id, time_budget_ms=100)
    client.advance(session.session_id, plan.best_action, observation)

The messages are pomcpe.v1.planner_service_pb2's, generated from the
service's .proto (proto/pomcpe/v1/planner_service.proto, whose comments are
the API's reference). Use Debian's /usr/bin/python3, which has
python3-grpcio and python3-protobuf.
"""

from pomcpe.client import PomcpeClient

__version__ = "3.1.0"
__all__ = ["PomcpeClient", "__version__"]
