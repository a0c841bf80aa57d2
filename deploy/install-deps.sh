#!/usr/bin/env bash
# The one install step of the project: the Debian 12 packages needed to build, test and run swarm.
# Idempotent: packages already present are skipped by apt-get; safe to run again.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  python3                                  # idl/ros2_idl.py: the ROS 2 forms of idl/swarm.idl (at build time)
  cyclonedds-dev cyclonedds-tools          # DDS C API, idlc, ddsperf
  libddsc0debian libssl-dev openssl        # secure mode: Cyclone's DDS Security plugins, libcrypto (docs/SECURITY.md)
  libeigen3-dev                            # fixed-size linear algebra
  libspdlog-dev libfmt-dev                 # logging
  libyaml-cpp-dev                          # scenario files
  nlohmann-json3-dev                       # --json output
  libcli11-dev                             # the swarm command line
  libsqlite3-dev sqlite3                   # the run recorder
  libtinyxml2-dev                          # isolated runs: each process's Cyclone DDS config, edited as XML
  libcairo2-dev                            # report pictures (PNG/SVG)
  libgtest-dev libgmock-dev googletest     # tests
  libbenchmark-dev                         # micro-benchmarks
  clang-format clang-tidy                  # style by machine: deploy/style.sh (.clang-format, .clang-tidy)
  clang libclang-rt-14-dev                 # fuzzers: clang 14's libFuzzer, ASan and UBSan runtimes (the fuzz preset)
  iproute2 nftables procps                 # network-namespace isolation, fault injection
  libfastrtps-dev fastddsgen default-jre-headless  # interop tests: Fast DDS 2.9 and its IDL compiler (Java)
  podman podman-compose runc netavark aardvark-dns iptables debootstrap  # containers: deploy/podman, tests/containers
  libboost-dev chromium                    # swarm view: Boost.Beast/Asio (header-only); swarm view's and swarm reproduce's pages tested in headless Chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
