// The YAML document of a scenario: how many documents a text holds (and where), and the
// `--set KEY.PATH=VALUE` overrides applied to it before it is read. Private to swarm_scenario.
#include <yaml-cpp/eventhandler.h>

#include <charconv>
#include <optional>
#include <sstream>

#include "sections.hpp"

namespace swarm::scenario {
namespace detail {
namespace {

// Not YAML::LoadAll: yaml-cpp 0.7 (Debian 12) loops forever in it, allocating a null document per
// turn, on malformed text such as a leading ',' (the parser reports a document without consuming
// anything; fixed upstream in jbeder/yaml-cpp#1319).
class DocumentReader : public YAML::EventHandler {
 public:
  std::vector<DocumentMarks> docs;
  void OnDocumentStart(const YAML::Mark& m) override {
    docs.push_back({m, m});
    at_root_ = true;
  }
  void OnDocumentEnd() override { at_root_ = false; }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (at_root_) docs.back().root = m;
    at_root_ = false;
  }
  bool at_root_ = false;
};

// A copy of `n` without the marks of the text it was read from: an overridden value has no line
// in the file, so its errors name the key alone.
YAML::Node unmarked(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  YAML::Node out;
  if (n.IsSequence()) {
    out = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& e : n) out.push_back(unmarked(e));
  } else if (n.IsMap()) {
    out = YAML::Node(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first.Scalar()] = unmarked(kv.second);
  }
  return out;
}

}  // namespace

std::vector<DocumentMarks> read_documents(const std::string& text, int max) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentReader reader;
  for (int i = 0; i < max && parser.HandleNextDocument(reader); ++i) {}
  return reader.docs;
}

void apply_override(YAML::Node& root, const Override& o) {
  const auto bad = [&o](const std::string& why) { return ScenarioError("--set", 0, o.path, why); };
  YAML::Node value;
  try {
    value = unmarked(YAML::Load(o.value));
  } catch (const YAML::Exception& e) {
    throw bad("the value '" + o.value + "' is not YAML: " + e.msg);
  }
  // Steps of the path: a key, or a key followed by [i] indexes.
  struct Step {
    std::string key;
    std::optional<std::size_t> index;
  };
  std::vector<Step> steps;
  std::string done;
  for (std::size_t at = 0; at <= o.path.size();) {
    const std::size_t dot = std::min(o.path.find('.', at), o.path.size());
    std::string part = o.path.substr(at, dot - at);
    at = dot + 1;
    const std::size_t open = part.find('[');
    const std::string key = part.substr(0, open);
    if (key.empty()) throw bad("expected KEY.PATH=VALUE with keys separated by dots");
    steps.push_back({key, std::nullopt});
    for (std::size_t p = open; p != std::string::npos; p = part.find('[', p + 1)) {
      const std::size_t close = part.find(']', p);
      const std::string digits = close == std::string::npos ? "" : part.substr(p + 1, close - p - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw bad("a list element is KEY[INDEX], e.g. faults[0]");
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec != std::errc() || end != digits.data() + digits.size())  // std::stoul threw out_of_range here
        throw bad("list index " + digits + " is too large");
      steps.push_back({"", index});
    }
  }
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    const bool last = k + 1 == steps.size();
    YAML::Node next;
    if (st.index) {
      if (!cur.IsSequence() || *st.index >= cur.size())
        throw bad(done + " has no element " + std::to_string(*st.index) +
                  (cur.IsSequence() ? " (it has " + std::to_string(cur.size()) + ")" : " (it is not a list)"));
      done += "[" + std::to_string(*st.index) + "]";
      if (last) {
        cur[*st.index] = value;
        return;
      }
      next.reset(cur[*st.index]);
    } else {
      if (!cur.IsMap() && !cur.IsNull())
        throw bad((done.empty() ? std::string("the document") : done) + " is not a mapping of keys");
      done += (done.empty() ? "" : ".") + st.key;
      if (last) {
        cur[st.key] = value;
        return;
      }
      if (!cur[st.key]) cur[st.key] = YAML::Node(steps[k + 1].index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      next.reset(cur[st.key]);
    }
    cur.reset(next);
  }
}

}  // namespace detail

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set", 0, "", "expected KEY.PATH=VALUE (e.g. stop.max_steps=50), got '" + text + "'");
  return Override{text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace swarm::scenario
