// The parameter layer (include/annevo/params.h; docs/parameters.md).
#include "annevo/params.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "annevo/number_text.h"

namespace annevo {

namespace {

std::string lowered(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

bool bounded(double v) { return std::isfinite(v) && std::abs(v) < 1e299; }

// " in [lo, hi]", " >= lo", " <= hi" or "".
std::string boundsText(const ParamSpec& spec) {
  const bool lo = bounded(spec.min), hi = bounded(spec.max);
  if (lo && hi) return " in [" + numberText(spec.min, 6) + ", " + numberText(spec.max, 6) + "]";
  if (lo) return " >= " + numberText(spec.min, 6);
  if (hi) return " <= " + numberText(spec.max, 6);
  return "";
}

// What a value of `spec` must look like, for messages.
std::string expected(const ParamSpec& spec) {
  switch (spec.type) {
    case ParamType::Int:
      return "an integer" + boundsText(spec);
    case ParamType::Seed:
      return "an integer in [0, 18446744073709551615]";
    case ParamType::Real:
      return std::string(spec.allowInfinity ? "a number or inf" : "a finite number") + boundsText(spec);
    case ParamType::Bool:
      return "true or false (also yes/no, on/off, 1/0)";
    case ParamType::Choice:
      return "one of " + joined(spec.choices, ", ");
    case ParamType::Text:
      return "a text";
    case ParamType::RealList:
      return "numbers separated by commas" + (boundsText(spec).empty() ? "" : ", each" + boundsText(spec));
    case ParamType::Range:
      return "\"lo,hi\" with lo < hi" + (boundsText(spec).empty() ? "" : ", both" + boundsText(spec));
    case ParamType::Color:
      return "a colour as \"r g b\" (each in [0, 1]), #rrggbb or a name (red, green, blue, yellow, purple, "
             "orange, white, black, grey, brown, cyan)";
  }
  return "a value";
}

// Why a number failed from_chars, or "" if it parsed completely.
enum class NumberFault { None, Malformed, OutOfRange };

NumberFault readDouble(std::string_view text, double& v) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return NumberFault::Malformed;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec == std::errc::result_out_of_range) return NumberFault::OutOfRange;
  if (ec != std::errc() || ptr != end) return NumberFault::Malformed;
  return NumberFault::None;
}

template <class Integer>
NumberFault readInteger(std::string_view text, Integer& v) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return NumberFault::Malformed;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec == std::errc::result_out_of_range) return NumberFault::OutOfRange;
  if (ec != std::errc() || ptr != end) return NumberFault::Malformed;
  return NumberFault::None;
}

std::vector<std::string_view> splitOn(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t at = text.find(separator, from);
    parts.push_back(trimmed(text.substr(from, at == std::string_view::npos ? std::string_view::npos : at - from)));
    if (at == std::string_view::npos) break;
    from = at + 1;
  }
  return parts;
}

std::optional<std::array<double, 3>> readColor(std::string_view t) {
  static const std::pair<const char*, std::array<double, 3>> named[] = {
      {"red", {0.85, 0.1, 0.1}},     {"green", {0.1, 0.7, 0.1}},    {"blue", {0.1, 0.2, 0.85}},
      {"yellow", {0.95, 0.85, 0.1}}, {"purple", {0.55, 0.1, 0.75}}, {"violet", {0.55, 0.1, 0.75}},
      {"orange", {0.95, 0.5, 0.05}}, {"white", {1, 1, 1}},          {"black", {0, 0, 0}},
      {"grey", {0.5, 0.5, 0.5}},     {"gray", {0.5, 0.5, 0.5}},     {"brown", {0.55, 0.35, 0.2}},
      {"cyan", {0.1, 0.8, 0.85}}};
  for (const auto& [n, c] : named)
    if (t == n) return c;
  if (t.size() == 7 && t[0] == '#') {
    unsigned value = 0;
    auto [p, ec] = std::from_chars(t.data() + 1, t.data() + 7, value, 16);
    if (ec == std::errc() && p == t.data() + 7)
      return std::array<double, 3>{((value >> 16) & 255) / 255.0, ((value >> 8) & 255) / 255.0, (value & 255) / 255.0};
    return std::nullopt;
  }
  std::array<double, 3> c{};
  std::size_t k = 0, i = 0;
  while (i < t.size()) {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (i == t.size()) break;
    std::size_t j = i;
    while (j < t.size() && !std::isspace(static_cast<unsigned char>(t[j]))) ++j;
    const std::optional<double> x = parseReal(t.substr(i, j - i));
    if (k == 3 || !x || *x < 0 || *x > 1) return std::nullopt;
    c[k++] = *x;
    i = j;
  }
  if (k != 3) return std::nullopt;
  return c;
}

// "parameter Alpha", "attribute radius", or "--max-evaluations".
std::string label(const ParamOrigin& origin, const std::string& name) {
  return origin.noun.empty() ? origin.display(name) : origin.noun + " " + origin.display(name);
}

ParamSpec make(std::string name, ParamType type, std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.description = std::move(description);
  return s;
}

std::string listText(const std::vector<double>& numbers, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < numbers.size(); ++i) out += (i ? separator : "") + numberText(numbers[i]);
  return out;
}

}  // namespace

// --- syntax of single values ------------------------------------------------------

std::string_view trimmed(std::string_view text) {
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = text.find_last_not_of(" \t\r\n");
  return text.substr(b, e - b + 1);
}

std::optional<double> parseReal(std::string_view text) {
  double v = 0;
  if (readDouble(trimmed(text), v) != NumberFault::None || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view text) {
  long long v = 0;
  if (readInteger(trimmed(text), v) != NumberFault::None) return std::nullopt;
  return v;
}

std::optional<bool> parseBool(std::string_view text) {
  const std::string b = lowered(trimmed(text));
  if (b == "true" || b == "yes" || b == "on" || b == "1") return true;
  if (b == "false" || b == "no" || b == "off" || b == "0") return false;
  return std::nullopt;
}

// --- specs --------------------------------------------------------------------------

ParamSpec ParamSpec::integer(std::string name, long long def, long long min, long long max, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Int, std::move(description));
  s.defaultValue = {std::to_string(def), {static_cast<double>(def)}, static_cast<std::uint64_t>(def)};
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  return s;
}

ParamSpec ParamSpec::seed(std::string name, std::uint64_t def, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Seed, std::move(description));
  s.defaultValue = {std::to_string(def), {static_cast<double>(def)}, def};
  s.min = 0;
  s.max = 18446744073709551615.0;
  return s;
}

ParamSpec ParamSpec::real(std::string name, double def, double min, double max, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Real, std::move(description));
  s.defaultValue = {numberText(def), {def}};
  s.min = min;
  s.max = max;
  return s;
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Bool, std::move(description));
  s.defaultValue = {def ? "true" : "false", {def ? 1.0 : 0.0}};
  return s;
}

ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> choices,
                            std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Choice, std::move(description));
  const auto it = std::find(choices.begin(), choices.end(), def);
  if (it == choices.end()) throw std::logic_error("parameter " + s.name + ": default " + def + " is no choice");
  s.defaultValue = {def, {static_cast<double>(it - choices.begin())}};
  s.choices = std::move(choices);
  return s;
}

ParamSpec ParamSpec::text(std::string name, std::string def, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Text, std::move(description));
  s.defaultValue = {std::move(def), {}};
  return s;
}

ParamSpec ParamSpec::realList(std::string name, std::vector<double> def, double min, double max,
                              std::string description) {
  ParamSpec s = make(std::move(name), ParamType::RealList, std::move(description));
  s.defaultValue = {listText(def, ","), def};
  s.min = min;
  s.max = max;
  return s;
}

ParamSpec ParamSpec::range(std::string name, std::pair<double, double> def, double min, double max,
                           std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Range, std::move(description));
  s.defaultValue = {listText({def.first, def.second}, ","), {def.first, def.second}};
  s.min = min;
  s.max = max;
  return s;
}

ParamSpec ParamSpec::color(std::string name, std::array<double, 3> def, std::string description) {
  ParamSpec s = make(std::move(name), ParamType::Color, std::move(description));
  s.defaultValue = {listText({def[0], def[1], def[2]}, " "), {def[0], def[1], def[2]}};
  return s;
}

ParamSpec ParamSpec::withInfinity() && {
  allowInfinity = true;
  return std::move(*this);
}

ParamSpec ParamSpec::mandatory() && {
  required = true;
  defaultValue = {};
  return std::move(*this);
}

ParamSpec ParamSpec::withDefault(double value) const {
  if (type != ParamType::Int && type != ParamType::Real)
    throw std::logic_error("parameter " + name + ": a numeric default for a non-numeric parameter");
  if (type == ParamType::Int && value != std::floor(value))
    throw std::logic_error("parameter " + name + ": a fractional default for an integer");
  ParamSpec s = *this;
  s.defaultValue = {numberText(value), {value}, static_cast<std::uint64_t>(static_cast<long long>(value))};
  s.required = false;
  return s;
}

ParamSpec ParamSpec::withDefault(const std::string& value) const {
  ParamSpec s = *this;
  s.defaultValue = parseValue(*this, value, ParamOrigin{"default of " + name, {}, 0, {}, "parameter", {}});
  s.required = false;
  return s;
}

std::string ParamSpec::typeName() const {
  switch (type) {
    case ParamType::Int:
      return "int";
    case ParamType::Seed:
      return "seed";
    case ParamType::Real:
      return "real";
    case ParamType::Bool:
      return "bool";
    case ParamType::Choice:
      return "choice";
    case ParamType::Text:
      return "text";
    case ParamType::RealList:
      return "list";
    case ParamType::Range:
      return "range";
    case ParamType::Color:
      return "colour";
  }
  return "?";
}

std::string ParamSpec::allowedText() const {
  switch (type) {
    case ParamType::Choice:
      return joined(choices, "|");
    case ParamType::Bool:
      return "true|false";
    case ParamType::Color:
      return "r g b|#rrggbb|name";
    case ParamType::Text:
      return "any";
    case ParamType::Seed:
      return "[0, 2^64-1]";
    default:
      break;
  }
  const bool lo = bounded(min), hi = bounded(max);
  std::string range = "any";
  if (lo && hi)
    range = "[" + numberText(min, 6) + ", " + numberText(max, 6) + "]";
  else if (lo)
    range = ">= " + numberText(min, 6);
  else if (hi)
    range = "<= " + numberText(max, 6);
  if (type == ParamType::RealList) return "n,n,... " + range;
  if (type == ParamType::Range) return "lo,hi " + range;
  return range;
}

// --- origin ----------------------------------------------------------------------------

std::string ParamOrigin::display(const std::string& name) const {
  if (!flags) return prefix + name;
  std::string flag = "--" + name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

UserError ParamOrigin::error(const std::string& name, const std::string& message) const {
  auto it = lines.find(prefix + name);
  return UserError((context.empty() ? "" : context + ": ") + message, file, it == lines.end() ? line : it->second);
}

UserError ParamOrigin::error(const std::string& message) const {
  return UserError((context.empty() ? "" : context + ": ") + message, file, line);
}

// --- parsing ---------------------------------------------------------------------------

ParamValue parseValue(const ParamSpec& spec, std::string_view raw, const ParamOrigin& origin) {
  const std::string_view text = trimmed(raw);
  auto fail = [&](const std::string& why) -> UserError {
    return origin.error(spec.name, label(origin, spec.name) + " = \"" + std::string(raw) + "\": " + why);
  };
  auto expectedOnly = [&] { return fail("expected " + expected(spec)); };
  // One number of a Real, RealList or Range.
  auto real = [&](std::string_view t) {
    double v = 0;
    switch (readDouble(t, v)) {
      case NumberFault::OutOfRange:
        throw fail("outside the range of a double (about 1e-308 to 1e308); expected " + expected(spec));
      case NumberFault::Malformed:
        throw expectedOnly();
      case NumberFault::None:
        break;
    }
    if (std::isnan(v) || (std::isinf(v) && !(spec.allowInfinity && spec.type == ParamType::Real))) throw expectedOnly();
    if (v < spec.min || v > spec.max) throw expectedOnly();
    return v;
  };

  ParamValue value{std::string(text), {}};
  switch (spec.type) {
    case ParamType::Int: {
      long long v = 0;
      switch (readInteger(text, v)) {
        case NumberFault::OutOfRange:
          throw fail("too large for an integer; expected " + expected(spec));
        case NumberFault::Malformed:
          throw expectedOnly();
        case NumberFault::None:
          break;
      }
      if (static_cast<double>(v) < spec.min || static_cast<double>(v) > spec.max) throw expectedOnly();
      value.numbers = {static_cast<double>(v)};
      value.whole = static_cast<std::uint64_t>(v);
      break;
    }
    case ParamType::Seed: {
      std::uint64_t v = 0;
      if (!text.empty() && text.front() == '-') throw expectedOnly();
      switch (readInteger(text, v)) {
        case NumberFault::OutOfRange:
          throw fail("too large; expected " + expected(spec));
        case NumberFault::Malformed:
          throw expectedOnly();
        case NumberFault::None:
          break;
      }
      value.numbers = {static_cast<double>(v)};
      value.whole = v;
      break;
    }
    case ParamType::Real:
      value.numbers = {real(text)};
      break;
    case ParamType::Bool: {
      const std::optional<bool> b = parseBool(text);
      if (!b) throw expectedOnly();
      value.numbers = {*b ? 1.0 : 0.0};
      break;
    }
    case ParamType::Choice: {
      const auto it = std::find(spec.choices.begin(), spec.choices.end(), text);
      if (it == spec.choices.end()) throw expectedOnly();
      value.numbers = {static_cast<double>(it - spec.choices.begin())};
      break;
    }
    case ParamType::Text:
      break;
    case ParamType::RealList:
      if (text.empty()) throw expectedOnly();
      for (std::string_view part : splitOn(text, ',')) value.numbers.push_back(real(part));
      break;
    case ParamType::Range: {
      const std::vector<std::string_view> parts = splitOn(text, ',');
      if (parts.size() != 2) throw expectedOnly();
      value.numbers = {real(parts[0]), real(parts[1])};
      if (!(value.numbers[0] < value.numbers[1])) throw expectedOnly();
      break;
    }
    case ParamType::Color: {
      const std::optional<std::array<double, 3>> c = readColor(text);
      if (!c) throw expectedOnly();
      value.numbers = {(*c)[0], (*c)[1], (*c)[2]};
      break;
    }
  }
  return value;
}

ParamSet parseParams(const std::vector<ParamSpec>& specs, const ParamMap& given, const ParamOrigin& origin) {
  for (const auto& entry : given) {
    const std::string& name = entry.first;  // a plain name: clang 14 lambdas cannot capture bindings
    if (std::none_of(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; })) {
      std::vector<std::string> names;
      for (const ParamSpec& s : specs) names.push_back(origin.display(s.name));
      throw origin.error(name, "unknown " + label(origin, name) +
                                   " (known: " + (names.empty() ? std::string("none") : joined(names, ", ")) + ")");
    }
  }
  ParamSet set;
  set.specs_ = specs;
  set.origin_ = origin;
  for (const ParamSpec& spec : specs) {
    auto it = given.find(spec.name);
    if (it == given.end()) {
      if (spec.required)
        throw origin.error(spec.name, "missing " + label(origin, spec.name) + "; expected " + expected(spec));
      set.values_[spec.name] = spec.defaultValue;
    } else {
      set.values_[spec.name] = parseValue(spec, it->second, origin);
      set.given_.push_back(spec.name);
    }
    set.text_[spec.name] = set.values_[spec.name].text;
  }
  return set;
}

std::pair<ParamSet, ParamMap> parseKnown(const std::vector<ParamSpec>& specs, const ParamMap& given,
                                         const ParamOrigin& origin) {
  ParamMap known, rest;
  for (const auto& entry : given) {
    const std::string& name = entry.first;
    const bool declared = std::any_of(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; });
    (declared ? known : rest)[name] = entry.second;
  }
  return {parseParams(specs, known, origin), std::move(rest)};
}

ParamMap takePrefixed(ParamMap& from, const std::string& prefix) {
  ParamMap taken;
  for (auto it = from.begin(); it != from.end();) {
    if (it->first.compare(0, prefix.size(), prefix) == 0) {
      taken[it->first.substr(prefix.size())] = it->second;
      it = from.erase(it);
    } else {
      ++it;
    }
  }
  return taken;
}

std::pair<std::string, std::string> splitAssignment(const std::string& text, const ParamOrigin& origin) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw origin.error("expected NAME=VALUE, got \"" + text + "\"");
  return {std::string(trimmed(text.substr(0, eq))), text.substr(eq + 1)};
}

// --- ParamSet ------------------------------------------------------------------------

const ParamSpec& ParamSet::spec(const std::string& name, ParamType a, ParamType b) const {
  auto it = std::find_if(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name == name; });
  if (it == specs_.end()) throw std::logic_error("parameter " + name + " was not declared");
  if (it->type != a && it->type != b)
    throw std::logic_error("parameter " + name + " is a " + it->typeName() + ", read as another type");
  return *it;
}

long long ParamSet::getInt(const std::string& name) const {
  spec(name, ParamType::Int, ParamType::Int);
  return static_cast<long long>(values_.at(name).whole);
}

std::uint64_t ParamSet::getSeed(const std::string& name) const {
  spec(name, ParamType::Seed, ParamType::Seed);
  return values_.at(name).whole;
}

double ParamSet::getDouble(const std::string& name) const {
  spec(name, ParamType::Int, ParamType::Real);
  return values_.at(name).numbers.at(0);
}

bool ParamSet::getBool(const std::string& name) const {
  spec(name, ParamType::Bool, ParamType::Bool);
  return values_.at(name).numbers.at(0) != 0.0;
}

const std::string& ParamSet::getString(const std::string& name) const {
  if (!has(name)) throw std::logic_error("parameter " + name + " was not declared");
  return values_.at(name).text;
}

const std::vector<double>& ParamSet::getList(const std::string& name) const {
  spec(name, ParamType::RealList, ParamType::RealList);
  return values_.at(name).numbers;
}

std::pair<double, double> ParamSet::getRange(const std::string& name) const {
  spec(name, ParamType::Range, ParamType::Range);
  const std::vector<double>& v = values_.at(name).numbers;
  return {v.at(0), v.at(1)};
}

std::array<double, 3> ParamSet::getColor(const std::string& name) const {
  spec(name, ParamType::Color, ParamType::Color);
  const std::vector<double>& v = values_.at(name).numbers;
  return {v.at(0), v.at(1), v.at(2)};
}

bool ParamSet::wasGiven(const std::string& name) const {
  return std::find(given_.begin(), given_.end(), name) != given_.end();
}

bool ParamSet::has(const std::string& name) const { return values_.count(name) != 0; }

void ParamSet::setIfNotGiven(const std::string& name, double value) {
  const ParamSpec& s = spec(name, ParamType::Int, ParamType::Real);
  if (wasGiven(name)) return;
  if (!(value >= s.min && value <= s.max) || (s.type == ParamType::Int && value != std::floor(value)))
    throw std::logic_error("parameter " + name + ": preset value " + numberText(value) + " is outside its range");
  values_[name] = s.withDefault(value).defaultValue;
  text_[name] = values_[name].text;
  given_.push_back(name);
}

void ParamSet::setIfNotGiven(const std::string& name, const std::string& choice) {
  const ParamSpec& s = spec(name, ParamType::Choice, ParamType::Text);
  if (wasGiven(name)) return;
  if (s.type == ParamType::Choice && std::find(s.choices.begin(), s.choices.end(), choice) == s.choices.end())
    throw std::logic_error("parameter " + name + ": preset value " + choice + " is no choice");
  values_[name] = s.withDefault(choice).defaultValue;
  text_[name] = choice;
  given_.push_back(name);
}

// --- listings ---------------------------------------------------------------------------

std::string describeSpecs(const std::vector<ParamSpec>& specs, const std::string& indent) {
  auto padded = [](const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
  };
  std::size_t wName = 4, wType = 4, wDefault = 7, wRange = 5;
  for (const ParamSpec& p : specs) {
    wName = std::max(wName, p.name.size());
    wType = std::max(wType, p.typeName().size());
    wDefault = std::max(wDefault, (p.required ? std::string("(required)") : p.defaultText()).size());
    wRange = std::max(wRange, p.allowedText().size());
  }
  std::string out = indent + padded("name", wName) + "  " + padded("type", wType) + "  " + padded("default", wDefault) +
                    "  " + padded("range", wRange) + "  description\n";
  for (const ParamSpec& p : specs)
    out += indent + padded(p.name, wName) + "  " + padded(p.typeName(), wType) + "  " +
           padded(p.required ? std::string("(required)") : p.defaultText(), wDefault) + "  " +
           padded(p.allowedText(), wRange) + "  " + p.description + "\n";
  return out;
}

}  // namespace annevo
