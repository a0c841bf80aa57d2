#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

namespace swarm::scenario::detail {

namespace {

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

const char* range_text(Range r) {
  switch (r) {
    case Range::Any: return "";
    case Range::NonNegative: return ">= 0";
    case Range::Positive: return "> 0";
    case Range::Probability: return "in [0, 1]";
  }
  return "";
}

}  // namespace

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    // A truncation ("gauss" for "gaussian") counts as one edit.
    const bool prefix = word.size() >= 3 && c.size() > word.size() && c.compare(0, word.size(), word) == 0;
    const std::size_t d = prefix ? 1 : edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string not_one_of(const std::string& what, const std::string& word, const std::vector<std::string>& valid) {
  std::string msg = "unknown " + what + " '" + word + "'";
  const std::string near = nearest(word, valid);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  return msg + "; valid: " + join(valid);
}

void fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& message) {
  throw ScenarioError(file, line_of(at), key, message);
}

bool Errors::collect(const std::function<void()>& part) {
  const std::size_t before = list_.size();
  try {
    part();
  } catch (const ScenarioError& e) {
    for (const auto& one : e.errors()) list_.push_back(one);
  }
  return list_.size() == before;
}

void Errors::throw_if_any() const {
  if (list_.size() == 1) throw list_.front();
  if (!list_.empty()) throw ScenarioError(list_);
}

MapReader::MapReader(const YAML::Node& node, std::string path, const std::string& file, Errors* errors)
    : node_(node), path_(std::move(path)), file_(file), errors_(errors) {
  if (!node_.IsMap())
    fail(file_, node_, path_.empty() ? std::string("(document)") : path_,
         "expected a mapping of keys, got " + describe(node_));
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail(file_, kv.first, path_, "keys must be plain words");
    if (!seen.insert(kv.first.Scalar()).second) fail(file_, kv.first, key_path(kv.first.Scalar()), "key given twice");
  }
}

std::string MapReader::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool MapReader::has(const std::string& key) const { return node(key).IsDefined(); }

YAML::Node MapReader::node(const std::string& key) const {
  for (const auto& kv : node_)
    if (kv.first.Scalar() == key) return kv.second;
  return YAML::Node(YAML::NodeType::Undefined);
}

void MapReader::allow(const std::vector<std::string>& allowed) const {
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      const ScenarioError e(file_, line_of(kv.first), key_path(k), not_one_of("key", k, allowed));
      if (errors_ == nullptr) throw e;
      errors_->add(e);
    }
  }
}

void MapReader::fail_at(const std::string& key, const std::string& message) const {
  for (const auto& kv : node_) {
    if (kv.first.Scalar() != key) continue;
    const int line = kv.second.IsNull() ? 0 : line_of(kv.second);
    throw ScenarioError(file_, line > 0 ? line : line_of(kv.first), key_path(key), message);
  }
  throw ScenarioError(file_, line_of(node_), key_path(key), message);
}

void MapReader::fail_here(const std::string& message) const {
  fail(file_, node_, path_.empty() ? std::string("(document)") : path_, message);
}

double MapReader::to_number(const YAML::Node& n, const std::string& path, const std::string& file, Range range) {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    fail(file, n, path, "expected a number, got " + describe(n));
  const bool ok = range == Range::Any || (range == Range::NonNegative && v >= 0.0) ||
                  (range == Range::Positive && v > 0.0) || (range == Range::Probability && v >= 0.0 && v <= 1.0);
  if (!ok) fail(file, n, path, "must be " + std::string(range_text(range)) + ", got " + n.Scalar());
  return v;
}

Vec3 MapReader::to_point(const YAML::Node& n, const std::string& path, const std::string& file, int dims) {
  const char* shape = dims == 2 ? "[x, y]" : "[x, y, z]";
  if (!n.IsSequence()) fail(file, n, path, std::string("expected a point ") + shape + ", got " + describe(n));
  if (static_cast<int>(n.size()) != dims)
    fail(file, n, path,
         "expected " + std::to_string(dims) + " coordinates " + shape + " for a " + std::to_string(dims) +
             "D field, got " + std::to_string(n.size()));
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < dims; ++k) p[k] = to_number(n[k], path + "[" + std::to_string(k) + "]", file, Range::Any);
  return p;
}

YAML::Node MapReader::value(const std::string& key, const char* expected) const {
  const YAML::Node n = node(key);
  if (n.IsNull()) fail_at(key, std::string("expected ") + expected + ", got nothing");
  return n;
}

double MapReader::number(const std::string& key, double def, Range range) const {
  if (!has(key)) return def;
  return recorded(def, [&] { return to_number(value(key, "a number"), key_path(key), file_, range); });
}

double MapReader::required_number(const std::string& key, Range range) const {
  if (!has(key)) fail_at(key, "required number missing");
  return to_number(value(key, "a number"), key_path(key), file_, range);
}

std::optional<double> MapReader::optional_number(const std::string& key, Range range) const {
  if (!has(key)) return std::nullopt;
  return recorded(std::optional<double>(), [&] {
    return std::optional<double>(to_number(value(key, "a number"), key_path(key), file_, range));
  });
}

std::uint64_t MapReader::unsigned_integer(const std::string& key, std::uint64_t def, std::uint64_t min,
                                          std::uint64_t max) const {
  if (!has(key)) return def;
  return recorded(def, [&] {
    const YAML::Node n = value(key, "a whole number");
    std::uint64_t v = 0;
    const std::string s = n.IsScalar() ? n.Scalar() : std::string();
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    const std::string range = max == UINT64_MAX ? ">= " + std::to_string(min)
                                                : "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
    if (digits && ec == std::errc::result_out_of_range)
      fail(file_, n, key_path(key), "must be " + range + ", got " + s);
    if (!n.IsScalar() || s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail(file_, n, key_path(key), "expected a whole number " + range + ", got " + describe(n));
    if (v < min || v > max) fail(file_, n, key_path(key), "must be " + range + ", got " + s);
    return v;
  });
}

double MapReader::number_in(const std::string& key, double def, double lo, double hi, bool lo_open) const {
  if (!has(key)) return def;
  return recorded(def, [&] {
    const YAML::Node n = value(key, "a number");
    const double v = to_number(n, key_path(key), file_, Range::Any);
    if ((lo_open ? v <= lo : v < lo) || v > hi) {
      char range[96];
      std::snprintf(range, sizeof range, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
      fail(file_, n, key_path(key), std::string("must be in ") + range + ", got " + n.Scalar());
    }
    return v;
  });
}

bool MapReader::boolean(const std::string& key, bool def) const {
  if (!has(key)) return def;
  return recorded(def, [&] {
    const YAML::Node n = value(key, "true or false");
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      fail(file_, n, key_path(key), "expected true or false, got " + describe(n));
    return v;
  });
}

std::string MapReader::text(const std::string& key, const std::string& def) const {
  if (!has(key)) return def;
  const YAML::Node n = value(key, "text");
  if (!n.IsScalar()) fail(file_, n, key_path(key), "expected text, got " + describe(n));
  return n.Scalar();
}

std::string MapReader::string(const std::string& key, const std::string& def) const {
  return recorded(def, [&] { return text(key, def); });
}

std::string MapReader::choice(const std::string& key, const std::string& def, const std::vector<std::string>& valid,
                              const std::string& what) const {
  const auto get = [&] {
    const std::string v = text(key, def);
    if (std::find(valid.begin(), valid.end(), v) == valid.end())
      fail(file_, node(key), key_path(key), not_one_of(what, v, valid));
    return v;
  };
  // A default that is no valid choice (a required kind) cannot stand in: that throws.
  if (std::find(valid.begin(), valid.end(), def) == valid.end()) return get();
  return recorded(def, get);
}

Vec3 MapReader::point(const std::string& key, const Vec3& def, int dims) const {
  if (!has(key)) return def;
  return recorded(def, [&] { return to_point(value(key, "a point"), key_path(key), file_, dims); });
}

Vec3 MapReader::required_point(const std::string& key, int dims) const {
  if (!has(key)) fail_at(key, "required point missing");
  return to_point(value(key, "a point"), key_path(key), file_, dims);
}

MapReader MapReader::map(const std::string& key) const {
  if (!has(key)) fail_at(key, "required section missing");
  return MapReader(value(key, "a mapping of keys"), key_path(key), file_, errors_);
}

std::vector<YAML::Node> MapReader::sequence(const std::string& key) const {
  const YAML::Node n = value(key, "a list");
  if (!n.IsSequence()) fail(file_, n, key_path(key), "expected a list, got " + describe(n));
  std::vector<YAML::Node> out;
  for (const auto& e : n) out.push_back(e);
  return out;
}

}  // namespace swarm::scenario::detail

namespace swarm::scenario {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace swarm::scenario
