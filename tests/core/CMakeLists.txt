# Unit tests of swarm_core (the mathematics of Ch. III-IV) and of `swarm analyze`.
swarm_add_test(core_tests
  SOURCES erf_test.cpp explorability_test.cpp information_dynamics_test.cpp filters_test.cpp filter_contract_test.cpp
          feasibility_test.cpp formation_test.cpp nmin_test.cpp noise_variance_test.cpp quantile_test.cpp
  LIBS swarm_core)
if(TARGET swarm_analyze)
  swarm_add_test(analyze_tests SOURCES analyze_test.cpp LIBS swarm_analyze nlohmann_json::nlohmann_json)
endif()
