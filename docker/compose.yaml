# podman compose / docker compose -f docker/compose.yaml up
#   One server (its sessions in the volume pomcpe-state), and a one-shot
#   client that plays a few Long Hallway episodes against it and exits.
# podman compose / docker compose -f docker/compose.yaml --profile scale up
#   Also: Redis, three replicas sharing it, and nginx in front of them on
#   127.0.0.1:50052 (docker/nginx/pomcpe.conf); any replica serves any
#   session, and one that dies loses only its search trees.
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: pomcpe:latest
    init: true
    ports:
      - "127.0.0.1:50051:50051"
      - "127.0.0.1:9464:9464"   # Prometheus scrapes http://HOST:9464/metrics
    volumes:
      - pomcpe-state:/var/lib/pomcpe
    command: ["--max_sessions=1000", "--v=1"]
  run:
    image: pomcpe:latest
    depends_on:
      - server
    entrypoint: ["pomcpe", "--server=server:50051", "--wait_for_server", "--timeout=60s", "run",
                 "--domain=long_hallway", "--params=k1=1,k2=1",
                 "--episodes=10", "--sims_per_step=10000", "--parallel=2"]
    restart: "no"

  redis:
    profiles: ["scale"]
    build:
      context: ..
      dockerfile: docker/redis/Dockerfile
    image: pomcpe-redis:latest
    volumes:
      - pomcpe-redis:/data
  replica1: &replica
    profiles: ["scale"]
    image: pomcpe:latest
    init: true
    depends_on:
      - redis
    command: ["--session_store=redis://redis:6379", "--v=1"]
    restart: unless-stopped
  replica2: *replica
  replica3: *replica
  nginx:
    profiles: ["scale"]
    build:
      context: ..
      dockerfile: docker/nginx/Dockerfile
    image: pomcpe-nginx:latest
    depends_on:
      - replica1
      - replica2
      - replica3
    ports:
      - "127.0.0.1:50052:50051"

volumes:
  pomcpe-state:
  pomcpe-redis:
