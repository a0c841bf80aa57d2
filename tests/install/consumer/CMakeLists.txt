# A project of a user's own that uses swarm's mathematics: found with find_package(swarm) in an
# install prefix (tests/install/install_test.sh builds it against a fresh `cmake --install`).
cmake_minimum_required(VERSION 3.22)
project(swarm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(swarm 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE swarm::core swarm::messages)
