// The name of an enumerator from a table, for enums whose values run 0, 1, 2, ... in
// declaration order (no explicit values): one line of names instead of a switch per enum.
// A new enumerator needs its name added to the table at the same place; a value outside
// the table gets `fallback` (where a switch would have let -Wswitch catch it).
#pragma once

#include <array>
#include <cstddef>

namespace occ {

template <typename Enum, std::size_t N>
constexpr const char* EnumName(Enum value, const std::array<const char*, N>& names,
                               const char* fallback) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : fallback;
}

}  // namespace occ
