# podman compose / docker compose -f docker/compose.yaml up
#   One server (its sessions in the volume pomcpe-state), and a one-shot
#   client that plays a few Long Hallway episodes against it and exits.
# podman compose / docker compose -f docker/compose.yaml --profile scale up
#   Also: a Redis primary with two replicas and three Sentinels that fail it
#   over by themselves, three pomcpe replicas sharing it, and nginx in front
#   of them on 127.0.0.1:50052 (docker/nginx/pomcpe.conf). Any replica
#   serves any session; a pomcpe replica that dies loses only its search
#   trees, and the Redis primary's death loses no acknowledged step (each
#   write is confirmed by a Redis replica first). scripts/compose-test runs
#   it and kills one of each; docs/deploying.md says what each failure costs.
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
  # Two replicas: after a failover the promoted one still has one to
  # confirm each write (--session_store_replicas=1).
  redis-replica1: &redis-replica
    profiles: ["scale"]
    image: pomcpe-redis:latest
    depends_on:
      - redis
    entrypoint: ["pomcpe-redis-start", "replica", "redis"]
  redis-replica2: *redis-replica
  # Quorum 2 of 3: any one sentinel (or its machine) may be lost. The
  # primary is declared down after 1 s without an answer
  # (docker/redis/start.sh).
  sentinel1: &sentinel
    profiles: ["scale"]
    image: pomcpe-redis:latest
    depends_on:
      - redis
      - redis-replica1
      - redis-replica2
    entrypoint: ["pomcpe-redis-start", "sentinel", "redis"]
  sentinel2: *sentinel
  sentinel3: *sentinel
  replica1: &replica
    profiles: ["scale"]
    image: pomcpe:latest
    init: true
    depends_on:
      - sentinel1
      - sentinel2
      - sentinel3
    command: ["--session_store=redis-sentinel://sentinel1:26379,sentinel2:26379,sentinel3:26379/pomcpe",
              "--v=1"]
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
