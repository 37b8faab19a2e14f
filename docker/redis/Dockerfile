# Debian's redis-server, for compose.yaml's "scale" profile: the session
# store the replicas share. Append-only file on, in the volume at /data.
FROM debian:12
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends redis-server \
 && rm -rf /var/lib/apt/lists/* \
 && install -d -o redis -g redis /data
USER redis
VOLUME /data
EXPOSE 6379
ENTRYPOINT ["redis-server", "--bind", "0.0.0.0", "--protected-mode", "no", "--dir", "/data", \
            "--appendonly", "yes", "--save", ""]
