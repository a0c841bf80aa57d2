# swarm_security: secure mode's credentials (docs/SECURITY.md, "Secure mode"): a run CA, one
# identity per process, the governance and permissions documents (DDS Security 1.1) signed with
# OpenSSL's libcrypto, and the Cyclone configuration fragment that makes a process use them.
find_package(OpenSSL 3 REQUIRED)
add_library(swarm_security STATIC src/credentials.cpp)
target_include_directories(swarm_security PUBLIC include)
target_link_libraries(swarm_security PRIVATE OpenSSL::Crypto CycloneDDS::ddsc ${CMAKE_DL_LIBS})
