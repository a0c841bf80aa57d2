// The names of swarm_config's enums: every enumerator has one word, read back to itself, and a word
// that is no enumerator's is read as nothing (the YAML reader then names the valid words).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "swarm/config/scenario.hpp"

namespace swarm::scenario {
namespace {

template <class E>
void every_word_reads_back_to_its_enumerator(std::size_t count) {
  const std::vector<std::string> words = enum_names<E>();
  EXPECT_EQ(words.size(), count);
  EXPECT_EQ(std::set<std::string>(words.begin(), words.end()).size(), words.size()) << "a word given twice";
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::optional<E> e = parse_enum<E>(words[i]);
    ASSERT_TRUE(e.has_value()) << words[i];
    EXPECT_EQ(static_cast<std::size_t>(*e), i) << words[i] << ": the table lists the enumerators in order";
    EXPECT_EQ(to_string(*e), words[i]);
  }
  EXPECT_FALSE(parse_enum<E>("").has_value());
  EXPECT_FALSE(parse_enum<E>("no such word").has_value());
  EXPECT_STREQ(to_string(static_cast<E>(count)), "?");
}

TEST(ConfigNames, EveryEnumWordReadsBackToItsEnumeratorAndNoOtherWordReadsAtAll) {
  every_word_reads_back_to_its_enumerator<StrategyType>(8);
  every_word_reads_back_to_its_enumerator<Motion>(2);
  every_word_reads_back_to_its_enumerator<Filter>(2);
  every_word_reads_back_to_its_enumerator<NminVariant>(3);
  every_word_reads_back_to_its_enumerator<NminNoise>(2);
  every_word_reads_back_to_its_enumerator<NminDeltaZ>(3);
  every_word_reads_back_to_its_enumerator<Groups>(2);
  every_word_reads_back_to_its_enumerator<Security>(2);
  every_word_reads_back_to_its_enumerator<DdsNaming>(2);
  every_word_reads_back_to_its_enumerator<OnAgentExit>(2);
}

TEST(ConfigNames, TheFileFormatsWordsAreTheEnumsNames) {
  EXPECT_STREQ(to_string(OnAgentExit::keep_running), "continue");
  EXPECT_STREQ(to_string(StrategyType::surface_curve), "surface_curve");
  EXPECT_STREQ(to_string(Motion::single_integrator), "single_integrator");
  EXPECT_EQ(parse_enum<Filter>("hinf"), Filter::hinf);
}

TEST(ConfigNames, FishAndMissionStrategiesAreTheirTypes) {
  for (const std::string& word : strategy_types()) {
    const StrategyType t = *parse_enum<StrategyType>(word);
    EXPECT_EQ(is_fish(t), word.rfind("fish_", 0) == 0) << word;
    EXPECT_EQ(is_mission(t), word == "track_bearing" || word == "surface_curve") << word;
  }
}

}  // namespace
}  // namespace swarm::scenario
