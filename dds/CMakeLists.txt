# swarm_dds: small RAII wrappers over the Cyclone DDS C API (no C++ binding is packaged), the
# topic table (names, QoS) and the conversions between swarm_messages and the generated C types.
add_library(swarm_dds STATIC src/entity.cpp src/topics.cpp src/config.cpp src/fault_gate.cpp src/ingress.cpp src/discovery.cpp src/listener.cpp
            src/ros2_mirror.cpp)
target_include_directories(swarm_dds PUBLIC include)
target_link_libraries(swarm_dds PUBLIC swarm_messages swarm_wire swarm_faults CycloneDDS::ddsc PRIVATE swarm_idl)
