#!/usr/bin/env bash
# Builds the swarm image for podman from this machine's own build, with no registry:
#   1. the base image: Debian (this machine's release) from debootstrap --variant=minbase, with
#      the mirror of this machine's apt sources, plus exactly the Debian packages that hold the
#      shared libraries the built programs load (found with ldd and dpkg -S). Its tag names a hash
#      of that package list, so it is built once and reused while the list stays the same
#      (`podman rmi` it to rebuild);
#   2. the swarm image on top of it (podman build --network none, deploy/podman/Containerfile):
#      the built programs (debug info stripped), the scenarios and deploy/cyclonedds.xml, and the
#      label io.swarm.programs (size and mtime of the programs a run starts), which
#      `swarm run --isolation container` compares with its own programs.
#
#   deploy/podman/build-image.sh [--bin-dir build/release/bin] [--tag localhost/swarm:latest] [--json]
#
# Every podman command runs with CONTAINERS_CONF=deploy/podman/containers.conf (why: that file).
# Needs root (debootstrap, podman's rootful storage), podman, debootstrap. --json prints one
# object: the tags, whether the base was reused, build times and sizes. Exit code: 0 built,
# 1 a step failed, 2 bad usage or missing programs.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin_dir="$root/build/release/bin"
tag="localhost/swarm:latest"
json=0
while [ $# -gt 0 ]; do
  case "$1" in
    --bin-dir) bin_dir="$2"; shift 2 ;;
    --tag) tag="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "build-image: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
export CONTAINERS_CONF="$here/containers.conf"
# Seconds since a `date +%s%N` stamp, to the millisecond.
since() { local ms=$(( ($(date +%s%N) - $1) / 1000000 )); printf '%d.%03d' $((ms / 1000)) $((ms % 1000)); }
log() { if [ "$json" -eq 1 ]; then echo "build-image: $*" >&2; else echo "build-image: $*"; fi; }
for p in podman debootstrap ldd dpkg strip; do
  command -v "$p" >/dev/null || { echo "build-image: '$p' not found (bash deploy/install-deps.sh)" >&2; exit 2; }
done
programs=(swarm swarm-agent swarm-field-service swarm-recorder swarm-coordinator)
for p in "${programs[@]}"; do
  [ -x "$bin_dir/$p" ] || { echo "build-image: $bin_dir/$p is missing: build first (cmake --build --preset release)" >&2; exit 2; }
done

# ---- the packages the programs need --------------------------------------------------------------
mapfile -t libs < <(for p in "${programs[@]}"; do ldd "$bin_dir/$p"; done | awk '/=> \//{print $3}' | sort -u)
mapfile -t reals < <(readlink -f "${libs[@]}")
# One dpkg -S for all (a call takes a while): each library's real file, under /usr/lib or /lib
# (a package lists either; the two are one folder on Debian 12). Exact paths: a wildcard pattern
# makes dpkg read every file list (12 s).
owners="$(dpkg -S "${reals[@]}" "${reals[@]#/usr}" 2>/dev/null || true)"
# libddsc0debian also holds the DDS Security plugins, which are loaded at run time (not in ldd).
packages="$(printf '%s\n' "${reals[@]}" | awk -v owners="$owners" '
  BEGIN { n = split(owners, o, "\n"); for (k = 1; k <= n; ++k) { i = index(o[k], ": "); if (!i) continue;
          pkg = substr(o[k], 1, i - 1); sub(/[:,].*/, "", pkg); path = substr(o[k], i + 2); sub(/^\/usr/, "", path); by[path] = pkg } }
  { p = $0; sub(/^\/usr/, "", p); if (p in by) print by[p]; else print "MISSING " $0 }
  END { print "libddsc0debian" }' | sort -u)"
if grep -q '^MISSING ' <<<"$packages"; then
  echo "build-image: no Debian package holds $(grep '^MISSING ' <<<"$packages" | cut -d' ' -f2 | paste -sd' ' -)" >&2
  exit 1
fi
package_list="$(paste -sd, - <<<"$packages")"

. /etc/os-release
suite="${VERSION_CODENAME:?no VERSION_CODENAME in /etc/os-release}"
base="localhost/swarm-base:${suite}-$(printf '%s %s' "$suite" "$package_list" | sha256sum | cut -c1-12)"

# ---- 1. the base image (cached) ------------------------------------------------------------------
base_reused=true
base_s=0
if ! podman image exists "$base"; then
  base_reused=false
  # The mirror of this machine's apt sources (deb822 .sources or one-line .list), the archive's
  # first URI that serves the release itself (not -security); SWARM_DEBIAN_MIRROR overrides it.
  mirror="${SWARM_DEBIAN_MIRROR:-}"
  if [ -z "$mirror" ]; then
    mirror="$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk -v s="$suite" '
      /^URIs:/ {u=$2} /^Suites:/ {for (i=2;i<=NF;i++) if ($i==s) {print u; exit}}')"
  fi
  if [ -z "$mirror" ]; then
    mirror="$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
      awk -v s="$suite" '$1=="deb" {for (i=2;i<=NF;i++) if ($i ~ /^[a-z]+:\/\//) {if ($(i+1)==s) {print $i; exit}}}')"
  fi
  [ -n "$mirror" ] || { echo "build-image: no apt source for $suite found; set SWARM_DEBIAN_MIRROR" >&2; exit 1; }
  log "base image $base: debootstrap $suite from $mirror with ${package_list//,/ }"
  t0=$(date +%s%N)
  rootfs="$(mktemp -d /var/tmp/swarm-rootfs.XXXXXX)"
  trap 'rm -rf "$rootfs"' EXIT
  debootstrap --variant=minbase --include="$package_list" "$suite" "$rootfs" "$mirror" >"$rootfs.log" 2>&1 ||
    { tail -n 20 "$rootfs.log" >&2; rm -f "$rootfs.log"; echo "build-image: debootstrap failed" >&2; exit 1; }
  rm -f "$rootfs.log"
  # What a container never needs: package lists and caches, documentation, locales.
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/* "$rootfs"/var/cache/debconf/*-old \
         "$rootfs"/usr/share/doc/* "$rootfs"/usr/share/man/* "$rootfs"/usr/share/info/* "$rootfs"/var/log/*
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name 'locale.alias' -exec rm -rf {} + 2>/dev/null || true
  tar -C "$rootfs" --numeric-owner -c . | podman import --quiet - "$base" >/dev/null
  rm -rf "$rootfs"
  trap - EXIT
  base_s=$(since "$t0")
  log "base image built in ${base_s} s"
else
  log "base image $base: present, reused"
fi

# ---- 2. the swarm image --------------------------------------------------------------------------
t0=$(date +%s%N)
ctx="$(mktemp -d /var/tmp/swarm-image.XXXXXX)"
trap 'rm -rf "$ctx"' EXIT
mkdir -p "$ctx/bin" "$ctx/share/swarm/deploy"
for p in "${programs[@]}"; do strip --strip-debug -o "$ctx/bin/$p" "$bin_dir/$p"; done
cp -r "$root/scenarios" "$ctx/share/swarm/scenarios"
cp "$root/deploy/cyclonedds.xml" "$ctx/share/swarm/deploy/cyclonedds.xml"
# --layers=false: one image on top of the base, no intermediate layers to leave behind; the
# image the tag named before is removed once the new one has it (no untagged images pile up).
previous="$(podman image inspect --format '{{.Id}}' "$tag" 2>/dev/null || true)"
# The programs it was built from (isolation::programs_fingerprint computes the same).
fingerprint="$(for p in swarm-agent swarm-field-service swarm-recorder; do printf '%s:%s\n' "$p" "$(stat -c '%s:%Y' "$bin_dir/$p")"; done | paste -sd, -)"
podman build --quiet --network none --layers=false --build-arg "BASE=$base" --label "io.swarm.programs=$fingerprint" \
  -f "$here/Containerfile" -t "$tag" "$ctx" >/dev/null
rm -rf "$ctx"
trap - EXIT
if [ -n "$previous" ] && [ "$previous" != "$(podman image inspect --format '{{.Id}}' "$tag")" ]; then
  podman rmi "$previous" >/dev/null 2>&1 || log "the previous $tag ($previous) is still used; kept"
fi
image_s=$(since "$t0")
size_of() { podman image inspect --format '{{.Size}}' "$1"; }
log "image $tag built in ${image_s} s ($(( $(size_of "$tag") / 1000000 )) MB, base $(( $(size_of "$base") / 1000000 )) MB)"
if [ "$json" -eq 1 ]; then
  printf '{"image": "%s", "base": "%s", "base_reused": %s, "base_build_s": %s, "image_build_s": %s, "image_bytes": %s, "base_bytes": %s, "packages": "%s"}\n' \
    "$tag" "$base" "$base_reused" "$base_s" "$image_s" "$(size_of "$tag")" "$(size_of "$base")" "$package_list"
fi
