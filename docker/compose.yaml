# podman compose / docker compose -f docker/compose.yaml up
# A server, and a one-shot client that plays a few Long Hallway episodes
# against it and exits.
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: pomcpe:latest
    init: true
    ports:
      - "127.0.0.1:50051:50051"
    command: ["--max_sessions=1000", "--v=1"]
  run:
    image: pomcpe:latest
    depends_on:
      - server
    entrypoint: ["pomcpe", "--server=server:50051", "--wait_for_server", "--timeout=60s", "run",
                 "--domain=long_hallway", "--params=k1=1,k2=1",
                 "--episodes=10", "--sims_per_step=10000", "--parallel=2"]
    restart: "no"
