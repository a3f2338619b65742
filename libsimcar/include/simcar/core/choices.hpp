#pragma once
/// \file choices.hpp
/// Enums that files name by text (integrator, curve direction, joint layout, wheel profile,
/// readings): each enum declares, next to itself, `choices(E)` returning its values with their
/// names, and this header turns names into values once, at the edge, with an InputError that
/// lists what is allowed. Inside the library the enums are compared, never the text.

#include <array>
#include <cstddef>
#include <string>

#include "simcar/core/error.hpp"

namespace simcar {

template <class E>
struct Choice {
  E value;
  const char* name;
};

/// "a, b, c": the names of E's values, in order.
template <class E>
std::string choice_list() {
  std::string out;
  for (const auto& c : choices(E{})) out += std::string(out.empty() ? "" : ", ") + c.name;
  return out;
}

/// The name of a value ("?" for a value outside the list).
template <class E>
const char* name_of(E e) {
  for (const auto& c : choices(E{}))
    if (c.value == e) return c.name;
  return "?";
}

/// The value of a name; InputError (`field`) naming the text and the allowed names otherwise.
template <class E>
E parse_choice(const std::string& field, const std::string& text) {
  for (const auto& c : choices(E{}))
    if (text == c.name) return c.value;
  throw InputError(field, "'" + text.substr(0, 80) + "' is not one of " + choice_list<E>());
}

}  // namespace simcar
