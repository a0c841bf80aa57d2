# containers: one container per process under podman, for real (label container: root, podman,
# podman-compose, debootstrap, runc, netavark; deploy/install-deps.sh). Builds the image from this
# build once (the debootstrap base is cached between runs), runs a 5-agent thesis scenario as
# containers through `swarm compose` + deploy/podman/run.sh and through `swarm run --isolation
# container`, a container kill and a network partition beside the process fault runs, Ctrl-C and a
# killed launcher + `swarm clean`, and checks each time that the host is as before. A few minutes
# (more the first time: the base image); deploy/test.sh runs it alone.
swarm_add_test(container_tests
  SOURCES container_run_test.cpp container_launcher_test.cpp
  LIBS swarm_isolation swarm_recorder nlohmann_json::nlohmann_json
  LABELS container
  TIMEOUT 1500)
add_dependencies(container_tests swarm swarm-agent swarm-field-service swarm-recorder swarm-coordinator)
