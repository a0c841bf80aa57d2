# swarm_surface: 3D level-surface curve tracking of thesis Ch. VII, pure (no DDS, no logging, no
# clock): the Fig. 38 layout, the discretised Taubin estimate (Alg. 7.2.1, condition (138)),
# geodesic curvature (Alg. 7.2.3), the Hessian from curvatures (eq. (151)-(154)), the steering
# law (eq. (130)), and the team that every agent of a surface_curve run steps (team.hpp).
add_library(swarm_surface STATIC src/taubin.cpp src/steering.cpp src/team.cpp)
target_include_directories(swarm_surface PUBLIC include)
target_link_libraries(swarm_surface PUBLIC swarm_core swarm_field swarm_config)
