# containers: one container per process under podman, for real (label container: root, podman,
# podman-compose, debootstrap, netavark; deploy/install-deps.sh). Builds the image from this
# build (the debootstrap base is cached between runs), runs a 5-agent thesis scenario as
# containers, compares it with the process run, and checks that the host is as before. A few
# minutes the first time (the base image), under one minute after; deploy/test.sh runs it alone.
swarm_add_test(container_tests
  SOURCES container_run_test.cpp
  LIBS swarm_isolation nlohmann_json::nlohmann_json
  LABELS container
  TIMEOUT 1200)
add_dependencies(container_tests swarm swarm-agent swarm-field-service swarm-recorder swarm-coordinator)
