#include <cstdio>

#include "commands.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const scenario::ScenarioError& e) {  // a bad scenario or flag: nothing was started
    for (const auto& one : e.errors()) std::fprintf(stderr, "error: %s\n", one.what());
    return runtime::kExitUsage;
  } catch (const recorder::DatabaseError& e) {  // no such run, or not a run database
    std::fprintf(stderr, "error: %s\n", e.what());
    return runtime::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return runtime::kExitFailure;
  }
}

}  // namespace swarm::cli
