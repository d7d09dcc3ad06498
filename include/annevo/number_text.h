// annevo::numberText — numbers in messages and files as a user would write
// them: whole numbers without exponent or decimals (100000, not 1e+05 or
// 100000.000000), others in the shortest form that reads back exactly (0.1,
// not 0.10000000000000001), or rounded to `significant` digits when given.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace annevo {

inline std::string numberText(double v, int significant = 0) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  if (significant > 0) {
    std::snprintf(buf, sizeof buf, "%.*g", significant, v);
    return buf;
  }
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return std::to_string(v);
  return std::string(buf, ptr);
}

}  // namespace annevo
