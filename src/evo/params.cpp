// Parameter declarations and checking (include/evo/params.h).
#include "evo/params.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "annevo/number_text.h"

namespace evo {

namespace {

// Shortest text that reads back as exactly v (0.1 prints as "0.1", not
// "0.10000000000000001"); whole numbers without exponent.
std::string formatNumber(double v) { return annevo::numberText(v); }

std::string lowered(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string rangeText(const ParamSpec& spec) {
  const bool lo = spec.min > -1e299, hi = spec.max < 1e299;
  if (lo && hi) return " in [" + formatNumber(spec.min) + ", " + formatNumber(spec.max) + "]";
  if (lo) return " >= " + formatNumber(spec.min);
  if (hi) return " <= " + formatNumber(spec.max);
  return "";
}

// Parses one value; returns the number (Bool as 0/1, Choice as its index).
double parseValue(const ParamSpec& spec, const std::string& raw, const std::string& context) {
  const std::string text = trim(raw);
  auto fail = [&](const std::string& expected) -> double {
    throw annevo::UserError(context + ": parameter " + spec.name + " = \"" + raw + "\": expected " + expected);
  };
  switch (spec.type) {
    case ParamType::Int: {
      long long v = 0;
      auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
        return fail("an integer" + rangeText(spec));
      if (static_cast<double>(v) < spec.min || static_cast<double>(v) > spec.max)
        return fail("an integer" + rangeText(spec));
      return static_cast<double>(v);
    }
    case ParamType::Double: {
      double v = 0;
      auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
        return fail("a finite number" + rangeText(spec));
      if (v < spec.min || v > spec.max) return fail("a number" + rangeText(spec));
      return v;
    }
    case ParamType::Bool: {
      // Case-insensitive: scenario files write "true", "True" or "TRUE".
      const std::string b = lowered(text);
      if (b == "true" || b == "1" || b == "yes" || b == "on") return 1.0;
      if (b == "false" || b == "0" || b == "no" || b == "off") return 0.0;
      return fail("true or false");
    }
    case ParamType::Choice: {
      auto it = std::find(spec.choices.begin(), spec.choices.end(), text);
      if (it == spec.choices.end()) return fail("one of " + joined(spec.choices));
      return static_cast<double>(it - spec.choices.begin());
    }
  }
  return fail("a value");
}

}  // namespace

ParamSpec ParamSpec::integer(std::string name, long long def, long long min, long long max, std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Int;
  s.defaultValue = std::to_string(def);
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  s.description = std::move(description);
  return s;
}

ParamSpec ParamSpec::real(std::string name, double def, double min, double max, std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Double;
  s.defaultValue = formatNumber(def);
  s.min = min;
  s.max = max;
  s.description = std::move(description);
  return s;
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Bool;
  s.defaultValue = def ? "true" : "false";
  s.description = std::move(description);
  return s;
}

ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> choices,
                            std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Choice;
  s.defaultValue = std::move(def);
  s.choices = std::move(choices);
  s.description = std::move(description);
  return s;
}

ParamSet parseParams(const std::vector<ParamSpec>& specs, const ParamMap& given, const std::string& context) {
  ParamSet set;
  set.specs_ = specs;
  for (const auto& [name, value] : given) {
    auto it = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; });
    if (it == specs.end()) {
      std::vector<std::string> names;
      for (const auto& s : specs) names.push_back(s.name);
      throw annevo::UserError(context + ": unknown parameter " + name + " (known: " + joined(names) + ")");
    }
  }
  for (const ParamSpec& spec : specs) {
    auto it = given.find(spec.name);
    const bool wasGiven = it != given.end();
    const std::string raw = wasGiven ? it->second : spec.defaultValue;
    set.numbers_[spec.name] = parseValue(spec, raw, context);
    set.values_[spec.name] = trim(raw);
    if (wasGiven) set.given_.push_back(spec.name);
  }
  return set;
}

std::pair<std::string, std::string> splitAssignment(const std::string& text, const std::string& context) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw annevo::UserError(context + ": expected NAME=VALUE, got \"" + text + "\"");
  return {trim(text.substr(0, eq)), text.substr(eq + 1)};
}

const ParamSpec& ParamSet::spec(const std::string& name) const {
  auto it = std::find_if(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name == name; });
  if (it == specs_.end()) throw std::logic_error("parameter " + name + " was not declared");
  return *it;
}

long long ParamSet::getInt(const std::string& name) const {
  if (spec(name).type != ParamType::Int) throw std::logic_error("parameter " + name + " is not an integer");
  return static_cast<long long>(numbers_.at(name));
}

double ParamSet::getDouble(const std::string& name) const {
  const ParamType t = spec(name).type;
  if (t != ParamType::Double && t != ParamType::Int) throw std::logic_error("parameter " + name + " is not a number");
  return numbers_.at(name);
}

bool ParamSet::getBool(const std::string& name) const {
  if (spec(name).type != ParamType::Bool) throw std::logic_error("parameter " + name + " is not a boolean");
  return numbers_.at(name) != 0.0;
}

const std::string& ParamSet::getString(const std::string& name) const {
  spec(name);
  return values_.at(name);
}

bool ParamSet::wasGiven(const std::string& name) const {
  return std::find(given_.begin(), given_.end(), name) != given_.end();
}

}  // namespace evo
