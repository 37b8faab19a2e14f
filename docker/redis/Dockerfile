# Debian's redis-server and redis-sentinel, for compose.yaml's "scale"
# profile: the session store the replicas share (a primary, its replicas,
# the sentinels that fail it over; compose.yaml sets each one's role).
# Append-only file on, in the volume at /data.
FROM debian:12
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends redis-server redis-sentinel \
 && rm -rf /var/lib/apt/lists/* \
 && install -d -o redis -g redis /data
COPY docker/redis/start.sh /usr/local/bin/pomcpe-redis-start
USER redis
VOLUME /data
EXPOSE 6379
ENTRYPOINT ["redis-server", "--bind", "0.0.0.0", "--protected-mode", "no", "--dir", "/data", \
            "--appendonly", "yes", "--save", ""]
