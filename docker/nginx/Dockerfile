# Debian's nginx-light with docker/nginx/pomcpe.conf, for compose.yaml's
# "scale" profile: one address for clients, session affinity and failover
# across the replicas.
FROM debian:12
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nginx-light \
 && rm -rf /var/lib/apt/lists/* \
 && rm -f /etc/nginx/sites-enabled/default
COPY docker/nginx/pomcpe.conf /etc/nginx/conf.d/pomcpe.conf
EXPOSE 50051
ENTRYPOINT ["nginx", "-g", "daemon off;"]
