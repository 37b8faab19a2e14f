# Sourced by scripts/container-test and scripts/compose-test: installs podman
# (and the packages $CONTAINER_PACKAGES names), points it at storage of its
# own in $CTR, and makes the debian:12 base image there once.
#
# There is no registry here: the `debian:12` base image is made once with
# debootstrap from the machine's apt mirror and cached in $CTR. runc, because
# podman's default crun refuses this host's hybrid cgroups; the ulimits,
# because root here lacks CAP_SYS_RESOURCE to raise them inside.
# shellcheck shell=bash
CTR=${CTR:-/var/tmp/pomcpe-containers}

need=()
for p in podman buildah debootstrap runc ${CONTAINER_PACKAGES:-}; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi

mkdir -p "$CTR"
cat > "$CTR/storage.conf" <<CONF
[storage]
driver = "overlay"
graphroot = "$CTR/storage"
runroot = "$CTR/runroot"
CONF
cat > "$CTR/containers.conf" <<'CONF'
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]
[engine]
runtime = "runc"
CONF
export CONTAINERS_STORAGE_CONF=$CTR/storage.conf CONTAINERS_CONF=$CTR/containers.conf

if ! podman image exists localhost/debian:12; then
  if [ -f "$CTR/debian12.tar" ]; then
    podman load -q -i "$CTR/debian12.tar" >/dev/null
  else
    echo "containers: making the debian:12 base image with debootstrap (a few minutes, once)"
    mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources)
    rm -rf "$CTR/rootfs"
    debootstrap --variant=minbase bookworm "$CTR/rootfs" "$mirror" >/dev/null
    rm -rf "$CTR"/rootfs/var/cache/apt/archives/*.deb "$CTR"/rootfs/var/cache/apt/*.bin \
           "$CTR"/rootfs/var/lib/apt/lists/* "$CTR/rootfs/etc/apt/sources.list"
    cp /etc/apt/sources.list.d/debian.sources "$CTR/rootfs/etc/apt/sources.list.d/"
    for f in /etc/apt/apt.conf.d/docker-* ; do [ -f "$f" ] && cp "$f" "$CTR/rootfs/etc/apt/apt.conf.d/"; done
    [ -f /etc/dpkg/dpkg.cfg.d/docker-apt-speedup ] && cp /etc/dpkg/dpkg.cfg.d/docker-apt-speedup "$CTR/rootfs/etc/dpkg/dpkg.cfg.d/"
    tar -C "$CTR/rootfs" --numeric-owner -c . | podman import -q --change 'CMD ["bash"]' - localhost/debian:12 >/dev/null
    rm -rf "$CTR/rootfs"
    podman save -q -o "$CTR/debian12.tar" localhost/debian:12
  fi
  podman tag localhost/debian:12 docker.io/library/debian:12
fi

