#!/bin/sh
# The roles of docker/compose.yaml's session store beside its primary (the
# image's default entrypoint):
#   start.sh replica PRIMARY_HOST    a redis-server replicating PRIMARY_HOST
#   start.sh sentinel PRIMARY_HOST   a Redis Sentinel watching it (quorum 2)
# The primary's host name is resolved once, here: Redis and Sentinel are
# single-threaded and resolve a name again on every reconnect, and while the
# primary's container is gone each lookup stalls them for seconds, long
# enough that a sentinel's failover aborts for want of a replica that
# answered in time.
set -eu
role=${1:?usage: start.sh replica|sentinel PRIMARY_HOST}
primary=${2:?usage: start.sh replica|sentinel PRIMARY_HOST}
ip=
for _ in $(seq 30); do
  ip=$(getent hosts "$primary" | awk '{print $1; exit}')
  [ -n "$ip" ] && break
  sleep 1
done
[ -n "$ip" ] || { echo "start.sh: cannot resolve $primary" >&2; exit 1; }
case $role in
  replica)
    exec redis-server --bind 0.0.0.0 --protected-mode no --dir /data --appendonly yes \
      --save '' --replicaof "$ip" 6379 ;;
  sentinel)
    cat >/tmp/sentinel.conf <<CONF
port 26379
protected-mode no
sentinel monitor pomcpe $ip 6379 2
sentinel down-after-milliseconds pomcpe 1000
sentinel failover-timeout pomcpe 5000
CONF
    exec redis-sentinel /tmp/sentinel.conf ;;
  *) echo "start.sh: the role is replica or sentinel, got '$role'" >&2; exit 2 ;;
esac
