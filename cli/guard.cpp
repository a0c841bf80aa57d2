#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {
namespace {

nlohmann::json error_json(const std::string& kind, const std::string& message, int exit_code) {
  return {{"error", {{"kind", kind}, {"message", message}}}, {"exit_code", exit_code}};
}

}  // namespace

int guarded(const std::function<int()>& body, bool json) {
  // With --json, stdout gets exactly one object: the command's, or this one on an error.
  const auto fail = [json](nlohmann::json j, const char* what) {
    std::fprintf(stderr, "error: %s\n", what);
    if (json) std::cout << j.dump(2) << std::endl;
    return j["exit_code"].get<int>();
  };
  try {
    return body();
  } catch (const scenario::ScenarioError& e) {  // a bad scenario or flag: nothing was started
    // Every error of the file, one line each; with --json also as one object, the first error's
    // place and the whole list.
    for (const auto& one : e.errors()) std::fprintf(stderr, "error: %s\n", one.what());
    nlohmann::json j = error_json("bad_input", e.what(), runtime::kExitUsage);
    j["error"].update({{"file", e.file()}, {"line", e.line()}, {"key", e.key()}, {"reason", e.message()}});
    nlohmann::json all = nlohmann::json::array();
    for (const auto& one : e.errors())
      all.push_back({{"file", one.file()}, {"line", one.line()}, {"key", one.key()}, {"reason", one.message()}});
    j["error"]["errors"] = all;
    if (json) std::cout << j.dump(2) << std::endl;
    return runtime::kExitUsage;
  } catch (const recorder::DatabaseError& e) {  // no such run, or not a run database
    return fail(error_json("bad_database", e.what(), runtime::kExitUsage), e.what());
  } catch (const std::exception& e) {
    return fail(error_json("failure", e.what(), runtime::kExitFailure), e.what());
  }
}

}  // namespace swarm::cli
