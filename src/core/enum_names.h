// The names of an enum's values in one table, from which its ToString, its parser and its validity check
// all come, so that every enum of the library is named, parsed and refused in the same words.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sges/core/format.h"

namespace sges::internal {

/// The values of enum E with their names, and the name of E itself ("Mixing").
template <class E>
struct EnumNames {
  const char* type;                               ///< The enum's name, for messages.
  std::vector<std::pair<E, const char*>> values;  ///< Every enumerator with its name.

  /// Returns the name of e; "invalid <type> (<n>)" for a value outside the enumerators.
  std::string Name(E e) const {
    for (const auto& [value, name] : values) {
      if (value == e) return name;
    }
    return InvalidEnumName(type, static_cast<int>(e));
  }

  /// Returns true if e is one of the enumerators.
  bool Has(E e) const {
    for (const auto& [value, name] : values) {
      if (value == e) return true;
    }
    return false;
  }

  /// Returns the names as a list: "a or b", "a, b or c".
  std::string Choices() const {
    std::string list;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i > 0) list += i + 1 == values.size() ? " or " : ", ";
      list += values[i].second;
    }
    return list;
  }

  /// Returns the value named text; throws std::invalid_argument "<field>: unknown value '<text>' (expected
  /// <choices>)" if none is.
  E Parse(const std::string& text, const std::string& field) const {
    for (const auto& [value, name] : values) {
      if (text == name) return value;
    }
    throw std::invalid_argument(field + ": unknown value '" + text + "' (expected " + Choices() + ")");
  }

  /// Returns "<field> = <n> is not a(n) <type> (<choices>)", the refusal of a value outside the enumerators.
  std::string NotOne(const std::string& field, E e) const {
    const char first = type[0];
    const bool vowel = first == 'A' || first == 'E' || first == 'I' || first == 'O' || first == 'U';
    return field + " = " + Str(static_cast<int>(e)) + " is not " + (vowel ? "an " : "a ") + type + " (" +
           Choices() + ")";
  }
};

}  // namespace sges::internal
