# swarm in a container: one image for every process (swarm, swarm-agent, swarm-field-service,
# swarm-recorder, swarm-coordinator). Debian 12 with exactly the Debian packages of
# deploy/install-deps.sh (the project's one install source), then the repository is built.
#
#   docker build -f deploy/Dockerfile -t swarm:latest .        (from the repository's root)
#   swarm compose --agents 3 bowl -o deploy/out/compose.yaml   (one container per process)
#
# Untested for build: the machine this project is developed on has no Docker engine and no
# registry; there deploy/podman/build-image.sh builds the image from the local build instead, and
# tests/containers runs the compose file under podman. What is checked of this file
# (tests/isolation/dockerfile_test.cpp): the instructions, the base image, that every COPY source
# exists and every built target is a CMake target. See docs/DEPLOYMENT.md.
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
# The dependencies first, so that editing the sources does not reinstall them.
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh

WORKDIR /opt/swarm
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCH=OFF \
 && cmake --build build --target swarm swarm-agent swarm-field-service swarm-recorder swarm-coordinator

# Scenarios and deploy/cyclonedds.xml are found under SWARM_HOME; the run folder is a volume.
ENV SWARM_HOME=/opt/swarm \
    PATH=/opt/swarm/build/bin:$PATH
WORKDIR /swarm
VOLUME ["/swarm/run"]
CMD ["swarm", "--help"]
