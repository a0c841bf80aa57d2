# swarm_spawn: fork and exec, the one place that does it (the launcher's supervisor and the
# isolation code's `ip`/`nft`/`podman` commands). Depends on nothing; no logging: typed errors.
add_library(swarm_spawn STATIC src/spawn.cpp)
target_include_directories(swarm_spawn PUBLIC include)
