#include "sges/core/options_description.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "sges/core/format.h"

namespace sges {
namespace {

// The largest magnitudes a double can hold exactly as an integer of each kind, exclusive: 2^63 and 2^64.
constexpr double kTwo63 = 9223372036854775808.0;
constexpr double kTwo64 = 18446744073709551616.0;

[[noreturn]] void Refuse(const OptionField& f, const std::string& value, const std::string& reason) {
  throw OptionError(f.owner, Refusal{f.member, f.key, value, reason});
}

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Str(v);
}

}  // namespace

OptionError::OptionError(std::string type, Refusal refusal)
    : std::invalid_argument(type + ": " + refusal.Text()),
      type_(std::move(type)),
      refusal_(std::move(refusal)) {}

NumberRange NumberRange::AtLeast(double lo) { return NumberRange{.min = lo}; }

NumberRange NumberRange::Above(double lo) { return NumberRange{.min = lo, .min_open = true}; }

NumberRange NumberRange::Closed(double lo, double hi) { return NumberRange{.min = lo, .max = hi}; }

NumberRange NumberRange::RightOpen(double lo, double hi) {
  return NumberRange{.min = lo, .max = hi, .max_open = true};
}

NumberRange NumberRange::Open(double lo, double hi) {
  return NumberRange{.min = lo, .max = hi, .min_open = true, .max_open = true};
}

NumberRange NumberRange::Or(double value, std::string meaning) const {
  NumberRange r = *this;
  r.has_special = true;
  r.special = value;
  r.special_meaning = std::move(meaning);
  return r;
}

bool NumberRange::Accepts(double v) const {
  if (!std::isfinite(v)) return false;
  if (has_special && v == special) return true;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

std::string NumberRange::Text(bool integer) const {
  const bool low = std::isfinite(min), high = std::isfinite(max);
  std::string text;
  if (low && high) {
    text = std::string("in ") + (min_open ? "(" : "[") + Num(min) + ", " + Num(max) + (max_open ? ")" : "]");
  } else if (low) {
    text = (integer ? "" : "a finite number ") + std::string(min_open ? "> " : ">= ") + Num(min);
  } else if (high) {
    text = (integer ? "" : "a finite number ") + std::string(max_open ? "< " : "<= ") + Num(max);
  } else {
    text = integer ? "an integer" : "a finite number";
  }
  if (has_special) text += " (or " + Num(special) + " for " + special_meaning + ")";
  return text;
}

OptionValue OptionField::Checked(const OptionValue& value) const {
  const std::string text = ToText(value);
  switch (kind) {
    case OptionKind::kBool:
      if (!std::holds_alternative<bool>(value)) Refuse(*this, text, "must be true or false");
      return value;
    case OptionKind::kChoice: {
      const auto* name = std::get_if<std::string>(&value);
      if (name != nullptr) {
        for (const auto& c : choices) {
          if (c == *name) return value;
        }
      }
      const bool vowel =
          !choice_type.empty() && std::string_view("AEIOU").find(choice_type[0]) != std::string_view::npos;
      Refuse(*this, text,
             std::string(vowel ? "is not an " : "is not a ") + choice_type + " (" + Accepted() + ")");
    }
    case OptionKind::kUnsigned: {
      std::uint64_t u = 0;
      if (const auto* p = std::get_if<std::uint64_t>(&value)) {
        u = *p;
      } else if (const auto* i = std::get_if<std::int64_t>(&value); i != nullptr && *i >= 0) {
        u = static_cast<std::uint64_t>(*i);
      } else if (const auto* d = std::get_if<double>(&value);
                 d != nullptr && *d >= 0 && *d < kTwo64 && std::floor(*d) == *d) {
        u = static_cast<std::uint64_t>(*d);
      } else {
        Refuse(*this, text, "must be an integer from 0 to 18446744073709551615");
      }
      return u;
    }
    case OptionKind::kInt: {
      std::int64_t i = 0;
      if (const auto* p = std::get_if<std::int64_t>(&value)) {
        i = *p;
      } else if (const auto* u = std::get_if<std::uint64_t>(&value);
                 u != nullptr && *u <= static_cast<std::uint64_t>(INT64_MAX)) {
        i = static_cast<std::int64_t>(*u);
      } else if (const auto* d = std::get_if<double>(&value);
                 d != nullptr && std::isfinite(*d) && std::floor(*d) == *d && *d >= -kTwo63 && *d < kTwo63) {
        i = static_cast<std::int64_t>(*d);
      } else {
        Refuse(*this, text, "must be an integer from " + Num(type_min) + " to " + Num(type_max));
      }
      const double v = static_cast<double>(i);
      if (v < type_min || v > type_max) {
        Refuse(*this, text, "must be an integer from " + Num(type_min) + " to " + Num(type_max));
      }
      if (!range.Accepts(v)) Refuse(*this, text, "must be " + range.Text(true));
      return i;
    }
    case OptionKind::kDouble: {
      double d = 0;
      if (const auto* p = std::get_if<double>(&value)) {
        d = *p;
      } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
        d = static_cast<double>(*i);
      } else if (const auto* u = std::get_if<std::uint64_t>(&value)) {
        d = static_cast<double>(*u);
      } else {
        Refuse(*this, text, "must be a number");
      }
      if (!range.Accepts(d)) Refuse(*this, text, "must be " + range.Text(false));
      return d;
    }
    case OptionKind::kNumbers: {
      std::vector<double> list;
      if (const auto* p = std::get_if<std::vector<double>>(&value)) {
        list = *p;
      } else if (const auto* d = std::get_if<double>(&value)) {
        list = {*d};
      } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
        list = {static_cast<double>(*i)};
      } else if (const auto* u = std::get_if<std::uint64_t>(&value)) {
        list = {static_cast<double>(*u)};
      } else {
        Refuse(*this, text, "must be " + Accepted());
      }
      for (std::size_t j = 0; j < list.size(); ++j) {
        if (!range.Accepts(list[j])) {
          Refuse(*this, text,
                 list.size() == 1 ? "must be " + range.Text(false)
                                  : "has entry " + std::to_string(j) + " = " + Num(list[j]) +
                                        ": each must be " + range.Text(false));
        }
      }
      return list;
    }
  }
  Refuse(*this, text, "has an unknown kind");
}

OptionValue OptionField::Parse(const std::string& text) const {
  const char* begin = text.data();
  const char* end = begin + text.size();
  switch (kind) {
    case OptionKind::kBool:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      Refuse(*this, text, "must be true or false");
    case OptionKind::kChoice:
      return Checked(text);
    case OptionKind::kUnsigned: {
      std::uint64_t u = 0;
      const auto r = std::from_chars(begin, end, u);
      if (text.empty() || r.ec != std::errc() || r.ptr != end) {
        Refuse(*this, text, "must be an integer from 0 to 18446744073709551615");
      }
      return u;
    }
    case OptionKind::kInt: {
      std::int64_t i = 0;
      const auto r = std::from_chars(begin, end, i);
      if (!text.empty() && r.ec == std::errc() && r.ptr == end) return Checked(i);
      // A whole number written as a double ("1e7" timesteps) is one too.
      char* stop = nullptr;
      const double d = std::strtod(text.c_str(), &stop);
      if (text.empty() || stop != text.c_str() + text.size()) Refuse(*this, text, "must be an integer");
      return Checked(d);
    }
    case OptionKind::kDouble: {
      char* stop = nullptr;
      const double d = std::strtod(text.c_str(), &stop);
      if (text.empty() || stop != text.c_str() + text.size()) Refuse(*this, text, "must be a number");
      return Checked(d);
    }
    case OptionKind::kNumbers: {
      // Comma-separated numbers with spaces around each allowed; blank text is the empty list.
      std::vector<double> list;
      if (text.find_first_not_of(' ') == std::string::npos) return Checked(list);
      for (std::size_t at = 0;;) {
        const std::size_t comma = text.find(',', at);
        const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        const std::size_t first = item.find_first_not_of(' ');
        const std::string number =
            first == std::string::npos ? "" : item.substr(first, item.find_last_not_of(' ') - first + 1);
        char* stop = nullptr;
        const double d = std::strtod(number.c_str(), &stop);
        if (number.empty() || stop != number.c_str() + number.size())
          Refuse(*this, text, "must be " + Accepted());
        list.push_back(d);
        if (comma == std::string::npos) break;
        at = comma + 1;
      }
      return Checked(list);
    }
  }
  Refuse(*this, text, "has an unknown kind");
}

std::string OptionField::Accepted() const {
  switch (kind) {
    case OptionKind::kBool:
      return "true or false";
    case OptionKind::kChoice: {
      std::string list;
      for (std::size_t i = 0; i < choices.size(); ++i) {
        if (i > 0) list += i + 1 == choices.size() ? " or " : ", ";
        list += choices[i];
      }
      return list;
    }
    case OptionKind::kUnsigned:
      return "an integer >= 0";
    case OptionKind::kInt:
      return range.Text(true);
    case OptionKind::kDouble:
      return range.Text(false);
    case OptionKind::kNumbers:
      return "a comma list of numbers (or one number), each " + range.Text(false);
  }
  return "";
}

std::string ToText(const OptionValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<V, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<V, double>) {
          return Num(v);
        } else if constexpr (std::is_same_v<V, std::vector<double>>) {
          std::string text;
          for (std::size_t j = 0; j < v.size(); ++j) {
            if (j > 0) text += ',';
            text += Num(v[j]);
          }
          return text;
        } else {
          return std::to_string(v);
        }
      },
      value);
}

nlohmann::json ToJsonValue(const OptionValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

OptionValue FromJsonValue(const nlohmann::json& json, const OptionField& field) {
  if (json.is_boolean()) return json.get<bool>();
  if (json.is_number_unsigned()) return json.get<std::uint64_t>();
  if (json.is_number_integer()) return json.get<std::int64_t>();
  if (json.is_number_float()) return json.get<double>();
  if (json.is_string()) return json.get<std::string>();
  if (json.is_array()) {
    std::vector<double> list;
    for (const auto& entry : json) {
      if (!entry.is_number()) Refuse(field, json.dump(), "must be " + field.Accepted());
      list.push_back(entry.get<double>());
    }
    return list;
  }
  Refuse(field, json.dump(), "must be " + field.Accepted());
}

}  // namespace sges
