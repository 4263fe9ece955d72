// A refused option, as a structure: which options type, which field, its value and why.
#pragma once

#include <stdexcept>
#include <string>

namespace sges {

/// Why an options struct is refused: the field, its value as text and the reason; an empty field means
/// the options were accepted.
struct Refusal {
  std::string field;   ///< The field's name in its struct ("warmup"; "alpha.delta" for a nested one).
  std::string key;     ///< Its key: flag "--key", config-file key, Python keyword ("warmup").
  std::string value;   ///< The refused value as text ("3").
  std::string reason;  ///< The predicate it fails ("must be >= subspace_dim (k) = 5").

  /// Returns true if something was refused.
  explicit operator bool() const { return !field.empty(); }
  /// Returns "<field> = <value> <reason>".
  std::string Text() const { return field + " = " + value + " " + reason; }
};

/// The exception a refused option raises: std::invalid_argument with the refusal's parts kept apart, so
/// that a command line can name its flag and a Python binding its keyword argument.
class OptionError : public std::invalid_argument {
 public:
  /// Builds the error "<type>: <field> = <value> <reason>".
  OptionError(std::string type, Refusal refusal);

  /// Returns the options type ("SelfGuidedOptions").
  const std::string& type() const { return type_; }
  /// Returns the refused field's name in that type ("warmup").
  const std::string& field() const { return refusal_.field; }
  /// Returns the refused field's key, the name users give it ("warmup"; "" if it has none).
  const std::string& key() const { return refusal_.key; }
  /// Returns the refused value as text.
  const std::string& value() const { return refusal_.value; }
  /// Returns why the value is refused.
  const std::string& reason() const { return refusal_.reason; }

 private:
  std::string type_;
  Refusal refusal_;
};

}  // namespace sges
