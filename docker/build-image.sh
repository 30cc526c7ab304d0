#!/usr/bin/env bash
# Builds the relayplan container image with podman (no Docker engine needed),
# and with --run smoke-runs it: start, relayctl health, SIGTERM, exit code 0.
# Not part of CI (minutes, and it needs podman); see docker/README.md.
#
# Usage: docker/build-image.sh [--tag NAME] [--run] [--no-build] [--scratch DIR]
#   --tag NAME     image name (default localhost/relayplan:dev)
#   --run          smoke-run the built image on 127.0.0.1 (host network)
#   --no-build     skip the build (with --run: smoke-run the image already built)
#   --scratch DIR  podman storage, config and base-image folder
#                  (default /var/tmp/relayplan-image; kept between runs so
#                  rebuilds reuse the cached layers; delete it to reclaim disk)
#
# Host workarounds (notes/ECOSYSTEM.md section 3): docker/containers.conf
# (runc, ulimits below the VM's hard limits) and docker/storage.conf.in
# (storage in the scratch folder), selected with CONTAINERS_CONF and
# CONTAINERS_STORAGE_CONF; the host's global configuration is not changed.
# When docker.io/library/debian:bookworm-slim is not in that storage (no
# registry access), the base image is made with debootstrap from
# deb.debian.org and imported under that name, so the Dockerfile keeps its
# plain FROM line.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tag="localhost/relayplan:dev"
run=0
build=1
scratch="${RELAYPLAN_IMAGE_SCRATCH:-/var/tmp/relayplan-image}"
base="docker.io/library/debian:bookworm-slim"

while [ $# -gt 0 ]; do
  case "$1" in
    --tag) tag="$2"; shift 2 ;;
    --run) run=1; shift ;;
    --no-build) build=0; shift ;;
    --scratch) scratch="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "build-image: unknown argument $1" >&2; exit 2 ;;
  esac
done

if ! command -v podman >/dev/null; then
  echo "build-image: podman not found; on Debian 12: apt-get install -y --no-install-recommends podman buildah runc debootstrap" >&2
  exit 1
fi

mkdir -p "$scratch"
scratch="$(cd "$scratch" && pwd)"
cp "$repo/docker/containers.conf" "$scratch/containers.conf"
sed "s#@SCRATCH@#$scratch#g" "$repo/docker/storage.conf.in" >"$scratch/storage.conf"
export CONTAINERS_CONF="$scratch/containers.conf"
export CONTAINERS_STORAGE_CONF="$scratch/storage.conf"

log() { echo "build-image: $*" >&2; }

# --- base image -------------------------------------------------------------
if [ "$build" -eq 1 ] && ! podman image exists "$base"; then
  if ! command -v debootstrap >/dev/null; then
    log "$base is not present and debootstrap is missing (apt-get install debootstrap)"
    exit 1
  fi
  log "$base not present: making it with debootstrap (about a minute)"
  rootfs="$scratch/rootfs"
  rm -rf "$rootfs"
  debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian >"$scratch/debootstrap.log" 2>&1 || {
    log "debootstrap failed; last lines of $scratch/debootstrap.log:"; tail -n 20 "$scratch/debootstrap.log" >&2; exit 1; }
  # The sources of the real slim image (deb822), instead of debootstrap's one-line sources.list.
  rm -f "$rootfs/etc/apt/sources.list"
  cat >"$rootfs/etc/apt/sources.list.d/debian.sources" <<'SOURCES'
Types: deb
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/cache/apt/archives/*.deb
  tar -C "$rootfs" -c . | podman import - "$base" >/dev/null
  rm -rf "$rootfs"
fi

# --- build --------------------------------------------------------------------
if [ "$build" -eq 1 ]; then
  log "building $tag from $repo"
  start=$(date +%s)
  podman build --pull=never --network host --format docker -f "$repo/docker/Dockerfile" -t "$tag" "$repo"
  elapsed=$(( $(date +%s) - start ))
  size=$(podman image inspect --format '{{.Size}}' "$tag")
  log "built $tag in ${elapsed}s, $(( size / 1000000 )) MB"
fi

[ "$run" -eq 1 ] || exit 0

# --- smoke run ----------------------------------------------------------------
free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
port=$(free_port)
metrics_port=$(free_port)
name="relayplan-smoke-$$"
cleanup() { podman rm -f "$name" >/dev/null 2>&1 || true; }
trap cleanup EXIT

log "smoke run: $name on 127.0.0.1:$port (metrics $metrics_port)"
podman run -d --name "$name" --network host "$tag" \
  "--listen=127.0.0.1:$port" "--metrics_listen=127.0.0.1:$metrics_port" --log_json >/dev/null
healthy=0
for _ in $(seq 1 50); do
  if podman exec "$name" relayctl health --server "127.0.0.1:$port" >/dev/null 2>&1; then healthy=1; break; fi
  sleep 0.2
done
if [ "$healthy" -ne 1 ]; then
  log "FAIL: relayctl health never succeeded"; podman logs "$name" >&2 || true; exit 1
fi
podman exec "$name" relayctl health --server "127.0.0.1:$port"
if command -v curl >/dev/null; then
  curl -sf "http://127.0.0.1:$metrics_port/metrics" | grep -m 3 '^relayplan_' || log "note: no relayplan_ metric lines yet"
fi
if [ "$port" = 50051 ]; then podman healthcheck run "$name" && log "HEALTHCHECK: healthy"; fi
stop_start=$(date +%s%3N)
podman stop -t 30 "$name" >/dev/null
code=$(podman inspect --format '{{.State.ExitCode}}' "$name")
log "stopped after $(( $(date +%s%3N) - stop_start )) ms, exit code $code"
podman logs "$name" 2>&1 | tail -n 3 >&2
if [ "$code" != 0 ]; then log "FAIL: exit code $code after SIGTERM"; exit 1; fi
log "smoke run OK"
