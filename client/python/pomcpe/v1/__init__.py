"""The messages and stubs of pomcpe.v1, generated at build time from
proto/pomcpe/v1/*.proto into this package (planner_service_pb2,
planner_service_pb2_grpc, summary_pb2)."""
