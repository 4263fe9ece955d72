// One description per options struct: each field declared once, with its name, its key (the flag, JSON key
// and Python keyword), a one-line doc, its default and its check. The command line's flags, --help, the
// config files, checkpoints, the Python keyword arguments and the structured refusals all come from it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "sges/core/option_error.h"

namespace sges {

/// An option's value as the command line, a config file or Python gives it (a list of numbers for kNumbers).
using OptionValue = std::variant<bool, std::int64_t, std::uint64_t, double, std::string, std::vector<double>>;

/// What an option field holds.
enum class OptionKind {
  kBool,      ///< true or false.
  kInt,       ///< A signed integer (int or std::int64_t member).
  kUnsigned,  ///< An unsigned 64-bit integer (seeds).
  kDouble,    ///< A number; finite unless its range says otherwise.
  kChoice,    ///< One of a list of names (an enum member).
  kNumbers,   ///< A list of numbers, each checked by the range (an Eigen::VectorXd member; empty by default).
};

/// The numbers a field accepts: an interval, and optionally one value outside it with a meaning of its own
/// (0 for "derive it from n").
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();  ///< Lower end.
  double max = std::numeric_limits<double>::infinity();   ///< Upper end.
  bool min_open = false;                                  ///< The lower end itself is refused.
  bool max_open = false;                                  ///< The upper end itself is refused.
  bool has_special = false;                               ///< special is accepted too.
  double special = 0.0;                                   ///< The value accepted outside the interval.
  std::string special_meaning;                            ///< What it means ("4 + floor(3 ln n)").

  /// Returns v >= lo.
  static NumberRange AtLeast(double lo);
  /// Returns v > lo.
  static NumberRange Above(double lo);
  /// Returns lo <= v <= hi.
  static NumberRange Closed(double lo, double hi);
  /// Returns lo <= v < hi.
  static NumberRange RightOpen(double lo, double hi);
  /// Returns lo < v < hi.
  static NumberRange Open(double lo, double hi);
  /// Returns this range with value accepted as well, meaning what meaning says.
  NumberRange Or(double value, std::string meaning) const;

  /// Returns true if v is accepted (a double must be finite as well).
  bool Accepts(double v) const;
  /// Returns the predicate in words: "a finite number > 0", ">= 1 (or 0 for ...)", "in [0, 1)".
  std::string Text(bool integer) const;
};

/// One field of an options struct as users see it.
struct OptionField {
  std::string name;                  ///< Its path in the described struct: "warmup", "sampler.alpha.delta".
  std::string owner;                 ///< The struct that declares it ("AlphaRuleOptions").
  std::string member;                ///< Its name in that struct ("delta").
  std::string key;                   ///< Flag "--key", JSON key, Python keyword (with '_' for '-').
  std::vector<std::string> aliases;  ///< Earlier keys of a renamed field, still accepted.
  std::string doc;                   ///< One line for --help and docstrings.
  OptionKind kind = OptionKind::kDouble;  ///< What it holds.
  std::string choice_type;                ///< kChoice: the enum's name ("StepKind").
  std::vector<std::string> choices;       ///< kChoice: the accepted names.
  NumberRange range;                      ///< kInt, kDouble: the accepted numbers.
  double type_min = 0.0;                  ///< kInt: the member type's smallest value.
  double type_max = 0.0;                  ///< kInt: the member type's largest value.
  OptionValue default_value;              ///< Its value in a default-constructed struct.

  /// Returns the value converted to this field's kind (an integral double to an integer, an integer to a
  /// double); throws OptionError naming the field if it has another type or is refused by the check.
  OptionValue Checked(const OptionValue& value) const;
  /// Returns the value read from text as the command line gives it; throws OptionError as Checked does.
  OptionValue Parse(const std::string& text) const;
  /// Returns what the check accepts, in words ("one of sgd, momentum, adam").
  std::string Accepted() const;
};

/// Returns value as text: "true", "3", "0.5", "sgd", "1,2.5" (a list of numbers; "" if empty).
std::string ToText(const OptionValue& value);
/// Returns value as JSON.
nlohmann::json ToJsonValue(const OptionValue& value);
/// Returns json as an option value (an array of numbers as a list of numbers); throws OptionError naming
/// field (owner, member, key) for an object, null, or an array with anything but numbers.
OptionValue FromJsonValue(const nlohmann::json& json, const OptionField& field);

/// The fields of options struct T, each declared once.
///
///   const OptionsDescription<StepOptions>& StepOptions::Description() {
///     static const auto d = OptionsDescription<StepOptions>("StepOptions")
///         .Add(&StepOptions::momentum, "momentum", "momentum", "beta of momentum",
///              NumberRange::RightOpen(0, 1));
///     return d;
///   }
template <class T>
class OptionsDescription {
 public:
  /// Starts the description of the struct named type.
  explicit OptionsDescription(std::string type) : type_(std::move(type)) {}

  /// Declares a bool, integer or floating-point field.
  template <class M>
  OptionsDescription& Add(M T::*member, std::string name, std::string key, std::string doc,
                          NumberRange range = {}) {
    static_assert(std::is_arithmetic_v<M>, "Add takes a bool or a number; AddChoice takes an enum");
    OptionField f = Field(name, std::move(key), std::move(doc));
    if constexpr (std::is_same_v<M, bool>) {
      f.kind = OptionKind::kBool;
    } else if constexpr (std::is_floating_point_v<M>) {
      f.kind = OptionKind::kDouble;
      f.range = range;
    } else if constexpr (std::is_same_v<M, std::uint64_t>) {
      f.kind = OptionKind::kUnsigned;
    } else {
      static_assert(std::is_signed_v<M> && sizeof(M) <= sizeof(std::int64_t), "a signed integer member");
      f.kind = OptionKind::kInt;
      f.range = range;
      f.type_min = static_cast<double>(std::numeric_limits<M>::min());
      f.type_max = static_cast<double>(std::numeric_limits<M>::max());
    }
    Entry e{std::move(f),
            [member](const T& o) -> OptionValue {
              if constexpr (std::is_same_v<M, bool> || std::is_same_v<M, std::uint64_t>) {
                return o.*member;
              } else if constexpr (std::is_floating_point_v<M>) {
                return static_cast<double>(o.*member);
              } else {
                return static_cast<std::int64_t>(o.*member);
              }
            },
            [member](T& o, const OptionValue& v) {
              if constexpr (std::is_same_v<M, bool>) {
                o.*member = std::get<bool>(v);
              } else if constexpr (std::is_same_v<M, std::uint64_t>) {
                o.*member = std::get<std::uint64_t>(v);
              } else if constexpr (std::is_floating_point_v<M>) {
                o.*member = static_cast<M>(std::get<double>(v));
              } else {
                o.*member = static_cast<M>(std::get<std::int64_t>(v));
              }
            }};
    return Push(std::move(e));
  }

  /// Declares a bool field whose key says the opposite of the member ("fixed-alpha" for adaptive).
  OptionsDescription& AddNegated(bool T::*member, std::string name, std::string key, std::string doc) {
    OptionField f = Field(name, std::move(key), std::move(doc));
    f.kind = OptionKind::kBool;
    Entry e{std::move(f), [member](const T& o) -> OptionValue { return !(o.*member); },
            [member](T& o, const OptionValue& v) { o.*member = !std::get<bool>(v); }};
    return Push(std::move(e));
  }

  /// Declares a list of numbers held in an Eigen::VectorXd member, each entry checked by range; the command
  /// line writes it as a comma list ("1,2.5,3"), JSON as an array, and one number is a list of one.
  OptionsDescription& AddNumbers(Eigen::VectorXd T::*member, std::string name, std::string key,
                                 std::string doc, NumberRange range = {}) {
    OptionField f = Field(name, std::move(key), std::move(doc));
    f.kind = OptionKind::kNumbers;
    f.range = range;
    Entry e{std::move(f),
            [member](const T& o) -> OptionValue {
              const Eigen::VectorXd& v = o.*member;
              return std::vector<double>(v.data(), v.data() + v.size());
            },
            [member](T& o, const OptionValue& v) {
              const auto& list = std::get<std::vector<double>>(v);
              o.*member =
                  Eigen::Map<const Eigen::VectorXd>(list.data(), static_cast<Eigen::Index>(list.size()));
            }};
    return Push(std::move(e));
  }

  /// Declares an enum field with the names of its values; enum_type names the enum in refusals.
  template <class E>
  OptionsDescription& AddChoice(E T::*member, std::string name, std::string key, std::string doc,
                                const char* enum_type, std::vector<std::pair<E, const char*>> names) {
    static_assert(std::is_enum_v<E>, "AddChoice takes an enum member");
    OptionField f = Field(name, std::move(key), std::move(doc));
    f.kind = OptionKind::kChoice;
    f.choice_type = enum_type;
    for (const auto& [value, text] : names) f.choices.emplace_back(text);
    Entry e{std::move(f),
            [member, names](const T& o) -> OptionValue {
              for (const auto& [value, text] : names) {
                if (o.*member == value) return std::string(text);
              }
              return std::to_string(static_cast<int>(o.*member));  // refused by the check
            },
            [member, names](T& o, const OptionValue& v) {
              for (const auto& [value, text] : names) {
                if (std::get<std::string>(v) == text) o.*member = value;
              }
            }};
    return Push(std::move(e));
  }

  /// Declares every field of inner, the description of a nested options struct, under name ("sampler.").
  template <class S>
  OptionsDescription& Nest(S T::*member, const std::string& name, const OptionsDescription<S>& inner) {
    for (const auto& ie : inner.entries()) {
      OptionField f = ie.field;
      f.name = name + "." + f.name;
      Entry e{std::move(f), [member, get = ie.get](const T& o) { return get(o.*member); },
              [member, put = ie.put](T& o, const OptionValue& v) { put(o.*member, v); }};
      e.field.default_value = e.get(T{});
      Push(std::move(e));
    }
    return *this;
  }

  /// Gives the field declared last an earlier key, still accepted where its key is (a renamed option).
  OptionsDescription& Alias(std::string old_key) {
    if (entries_.empty() || EntryOf(old_key) != nullptr) {
      throw std::logic_error(type_ + ": alias '" + old_key + "' has no field or names another");
    }
    entries_.back().field.aliases.push_back(std::move(old_key));
    return *this;
  }

  /// Returns the struct's name.
  const std::string& type() const { return type_; }

  /// Returns the fields in declaration order.
  std::vector<OptionField> fields() const {
    std::vector<OptionField> out;
    out.reserve(entries_.size());
    for (const auto& e : entries_) out.push_back(e.field);
    return out;
  }

  /// Returns the field with this key (or alias), or null.
  const OptionField* Find(std::string_view key) const {
    const Entry* e = EntryOf(key);
    return e == nullptr ? nullptr : &e->field;
  }

  /// Returns the field's value in o; throws std::out_of_range for an unknown key.
  OptionValue Get(const T& o, std::string_view key) const { return Known(key).get(o); }

  /// Sets the field to value, converted to its kind; throws OptionError naming the field if value is
  /// refused (o is then unchanged), and for a key no field has.
  void Set(T* o, std::string_view key, const OptionValue& value) const {
    const Entry* e = EntryOf(key);
    if (e == nullptr) throw UnknownKey(key, ToText(value));
    e->put(*o, e->field.Checked(value));
  }

  /// Sets the field from text as the command line gives it ("0.5", "true", "sgd"); throws as Set does.
  void SetText(T* o, std::string_view key, const std::string& text) const {
    const Entry* e = EntryOf(key);
    if (e == nullptr) throw UnknownKey(key, text);
    e->put(*o, e->field.Parse(text));
  }

  /// Returns the first field whose value is refused by its check, as a Refusal (empty if none is).
  Refusal Check(const T& o) const {
    for (const auto& e : entries_) {
      const OptionValue v = e.get(o);
      try {
        e.field.Checked(v);
      } catch (const OptionError& error) {
        return Refusal{e.field.name, e.field.key, error.value(), error.reason()};
      }
    }
    return {};
  }

  /// Returns {"key": value, ...} for every field.
  nlohmann::json ToJson(const T& o) const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& e : entries_) j[e.field.key] = ToJsonValue(e.get(o));
    return j;
  }

  /// Sets the fields json gives ({"key": value, ...}); throws OptionError for an unknown key or a refused
  /// value, o then holding the fields before it.
  void FromJson(const nlohmann::json& json, T* o) const {
    if (!json.is_object()) throw OptionError(type_, Refusal{"options", "", json.dump(), "is not an object"});
    for (auto it = json.begin(); it != json.end(); ++it) {
      const Entry* e = EntryOf(it.key());
      if (e == nullptr) throw UnknownKey(it.key(), it.value().dump());
      e->put(*o, e->field.Checked(FromJsonValue(it.value(), e->field)));
    }
  }

  /// One field with its accessors (for Nest and bindings).
  struct Entry {
    OptionField field;                                ///< The field.
    std::function<OptionValue(const T&)> get;         ///< Reads it.
    std::function<void(T&, const OptionValue&)> put;  ///< Writes a checked value of its kind.
  };
  /// Returns the fields with their accessors.
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  OptionField Field(const std::string& name, std::string key, std::string doc) const {
    OptionField f;
    f.name = name;
    f.owner = type_;
    f.member = name;
    f.key = std::move(key);
    f.doc = std::move(doc);
    return f;
  }

  OptionsDescription& Push(Entry e) {
    if (EntryOf(e.field.key) != nullptr) {
      throw std::logic_error(type_ + ": two fields have the key '" + e.field.key + "'");
    }
    e.field.default_value = e.get(T{});
    entries_.push_back(std::move(e));
    return *this;
  }

  const Entry* EntryOf(std::string_view key) const {
    for (const auto& e : entries_) {
      if (e.field.key == key) return &e;
      for (const auto& alias : e.field.aliases) {
        if (alias == key) return &e;
      }
    }
    return nullptr;
  }

  const Entry& Known(std::string_view key) const {
    const Entry* e = EntryOf(key);
    if (e == nullptr) throw std::out_of_range(type_ + ": no option '" + std::string(key) + "'");
    return *e;
  }

  OptionError UnknownKey(std::string_view key, const std::string& value) const {
    return OptionError(type_,
                       Refusal{std::string(key), std::string(key), value, "is not an option of " + type_});
  }

  std::string type_;
  std::vector<Entry> entries_;
};

}  // namespace sges
