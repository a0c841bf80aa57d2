#pragma once
// Validating access to one YAML mapping of a scenario file: typed getters that name the file,
// the line and the dotted key on every error, and a check that rejects unknown keys with the
// nearest valid one. Private to swarm_scenario.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::scenario::detail {

enum class Range { Any, NonNegative, Positive, Probability };

// "a, b, c"
std::string join(const std::vector<std::string>& words);
// The closest word of `candidates` to `word` by edit distance, or "" if none is close.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
// "unknown X 'w' (did you mean 'v'?; valid: a, b)"-style text.
std::string not_one_of(const std::string& what, const std::string& word, const std::vector<std::string>& valid);

[[noreturn]] void fail(const std::string& file, const YAML::Node& at, const std::string& key,
                       const std::string& message);

// The errors of one file, collected so that all of them are reported at once. A MapReader given
// an Errors records a bad value and goes on with the key's default, and records every unknown
// key; what cannot go on (a required key missing, an unknown kind, a cross-key check) throws, and
// collect() records it and abandons that part alone.
class Errors {
 public:
  void add(const ScenarioError& e) { list_.push_back(e); }
  // Runs `part`; records the ScenarioError that ends it. True if it ran to its end and recorded nothing.
  bool collect(const std::function<void()>& part);
  std::size_t size() const { return list_.size(); }
  // One ScenarioError holding every error recorded (nothing happens when there is none).
  void throw_if_any() const;

 private:
  std::vector<ScenarioError> list_;
};

class MapReader {
 public:
  // `node` must be a mapping (else ScenarioError at `path`). `path` is its dotted key ("" = root).
  // With `errors`, bad values and unknown keys are recorded there (see Errors), else thrown.
  MapReader(const YAML::Node& node, std::string path, const std::string& file, Errors* errors = nullptr);

  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;
  bool has(const std::string& key) const;
  YAML::Node node(const std::string& key) const;  // undefined if absent
  const YAML::Node& self() const { return node_; }
  const std::string& file() const { return file_; }
  Errors* errors() const { return errors_; }

  // Reject every key not in `allowed` (line of the offending key, nearest valid key suggested).
  void allow(const std::vector<std::string>& allowed) const;

  [[noreturn]] void fail_at(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) const;

  double number(const std::string& key, double def, Range range = Range::Any) const;
  double required_number(const std::string& key, Range range = Range::Any) const;
  std::optional<double> optional_number(const std::string& key, Range range = Range::Any) const;
  // A whole number in [min, max] (a value that does not fit std::uint64_t is out of range too).
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t def, std::uint64_t min = 0,
                                 std::uint64_t max = UINT64_MAX) const;
  // A number in [lo, hi] ((lo, hi] when lo_open): the range a run can execute.
  double number_in(const std::string& key, double def, double lo, double hi, bool lo_open = false) const;
  bool boolean(const std::string& key, bool def) const;
  std::string string(const std::string& key, const std::string& def) const;
  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& valid,
                     const std::string& what) const;
  // One of E's words (enum_names<E>()), as its enumerator: the one place a scenario's word becomes
  // an enum. Another word is an error naming the file, the line, the key and E's words.
  template <NamedEnum E>
  E choice(const std::string& key, E def, const std::string& what) const {
    return *parse_enum<E>(choice(key, to_string(def), enum_names<E>(), what));
  }
  // A point of `dims` (2 or 3) coordinates; a 2D point has z = 0.
  Vec3 point(const std::string& key, const Vec3& def, int dims) const;
  Vec3 required_point(const std::string& key, int dims) const;
  MapReader map(const std::string& key) const;  // key must be present; shares errors()
  // A sequence (possibly empty); element i's path is key[i].
  std::vector<YAML::Node> sequence(const std::string& key) const;

  // Conversions of an arbitrary node (path given), shared with sequence elements.
  static double to_number(const YAML::Node& n, const std::string& path, const std::string& file, Range range);
  static Vec3 to_point(const YAML::Node& n, const std::string& path, const std::string& file, int dims);

 private:
  // node(key), which must be present; an empty value ("key:" and nothing) is an error on the
  // key's own line (yaml-cpp marks an empty value at the next token).
  YAML::Node value(const std::string& key, const char* expected) const;
  // get(), or with errors_: def after recording the ScenarioError that get() threw.
  template <class T, class Get>
  T recorded(T def, Get get) const {
    if (errors_ == nullptr) return get();
    try {
      return get();
    } catch (const ScenarioError& e) {
      errors_->add(e);
      return def;
    }
  }
  std::string text(const std::string& key, const std::string& def) const;  // string() that throws

  YAML::Node node_;
  std::string path_;
  std::string file_;
  Errors* errors_ = nullptr;
};

}  // namespace swarm::scenario::detail
