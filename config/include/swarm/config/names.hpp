#pragma once
// The names of a configuration enum: what a scenario file spells, what JSON and logs print. Each
// enum E of swarm_config has one table, found by argument-dependent lookup as `names_of(E{})`;
// to_string, parse_enum and enum_names are the same three functions for all of them. The YAML
// reader (swarm_scenario) turns a file's word into the enum once, with parse_enum, and names the
// allowed words with enum_names when a word is not one of them.
#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace swarm::scenario {

template <class E>
struct Named {
  E value;
  const char* name;
};

// An enum with a name table: `std::span<const Named<E>> names_of(E)` in its namespace.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { names_of(e) } -> std::convertible_to<std::span<const Named<E>>>;
};

// The word of `e` ("?" for a value outside the table, which only a cast can make).
template <NamedEnum E>
constexpr const char* to_string(E e) {
  for (const Named<E>& n : names_of(E{}))
    if (n.value == e) return n.name;
  return "?";
}

// The enumerator spelled `word`, or nothing when it is none of enum_names<E>().
template <NamedEnum E>
constexpr std::optional<E> parse_enum(std::string_view word) {
  for (const Named<E>& n : names_of(E{}))
    if (word == n.name) return n.value;
  return std::nullopt;
}

// Every word of E, in the table's order (the order the docs list them).
template <NamedEnum E>
std::vector<std::string> enum_names() {
  std::vector<std::string> out;
  for (const Named<E>& n : names_of(E{})) out.emplace_back(n.name);
  return out;
}

}  // namespace swarm::scenario
