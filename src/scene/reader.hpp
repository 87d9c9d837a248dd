#pragma once
// The generic scene reader: typed access to "section.key" values of a TOML table, with each key
// declared once, beside the module that owns it, by its name, default and a one-line meaning.
//
// A module declares its keys at namespace scope in its .cpp, which registers them (the
// registry is what `granudiff keys` lists and what the unknown-key check accepts), and reads
// them with a Reader:
//
//   const Key kDt{"integrator.dt", 5e-4, "time step, > 0"};
//   const Key kTable{"integrator.table", "dormand-prince", "ERK table (see README)",
//                    "integrator.stepper = \"arkode\""};   // when it applies, if not always
//   ...
//   o.dt = in.number(kDt);               // default 5e-4, recorded in the resolved table
//   in.require(o.dt > 0, kDt, o.dt, "must be > 0");
//
// Defaults: a value (recorded when the key is absent), `required` (absent: an InputError
// "(missing)"), or `derived("text")` (the reader passes the value: in.number(kGammaMax, 100 * g)).
// Errors are InputError "key = value: allowed" on one line (src/core/errors.hpp).
#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <source_location>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <toml++/toml.h>

namespace granudiff {

struct Required {};
inline constexpr Required required{};
// A default that depends on other keys or on the command: `text` is how it is listed.
struct Derived {
  std::string text;
};
inline Derived derived(std::string text) {
  return Derived{std::move(text)};
}

// A declared default: a value, required, or derived.
class KeyDefault {
public:
  using Value = std::variant<std::monostate, double, std::int64_t, bool, std::string,
                             std::vector<double>, std::vector<std::string>>;
  KeyDefault(double v) : value_(v) {}
  KeyDefault(int v) : value_(std::int64_t{v}) {}
  KeyDefault(std::int64_t v) : value_(v) {}
  KeyDefault(bool v) : value_(v) {}
  KeyDefault(const char* v) : value_(std::string(v)) {}
  KeyDefault(std::string v) : value_(std::move(v)) {}
  KeyDefault(std::initializer_list<double> v) : value_(std::vector<double>(v)) {}
  KeyDefault(std::vector<std::string> v) : value_(std::move(v)) {}
  KeyDefault(Required) : text_("required") {}
  KeyDefault(Derived d) : text_(std::move(d.text)) {}

  const Value& value() const { return value_; }
  // As listed by `granudiff keys`: the TOML value, "required", or the derived text.
  std::string text() const;

private:
  Value value_;
  std::string text_;
};

// When a key applies, if not always: a text for listings and messages ("integrator.stepper =
// \"arkode\""), or only_with(key, why): only with another key given, which --unset of that key
// then removes as well (the calibration keys go with agitation.temperature).
struct KeyCondition {
  KeyCondition() = default;
  KeyCondition(std::string text) : text(std::move(text)) {}
  KeyCondition(const char* text) : text(text) {}
  std::string text;
  std::string with_key; // "section.key" or ""
};
inline KeyCondition only_with(const std::string& key, const std::string& why) {
  KeyCondition c("with " + key + (why.empty() ? "" : " (" + why + ")"));
  c.with_key = key;
  return c;
}

// The parts of a key "section.key": the section, and the key within it.
inline std::string key_section(const std::string& name) {
  return name.substr(0, name.find('.'));
}
inline std::string key_name(const std::string& name) {
  return name.substr(name.find('.') + 1);
}

// What the registry holds of a declared key.
struct KeyInfo {
  std::string name;         // "section.key"
  std::string default_text; // as listed
  std::string description;  // one line
  std::string when;         // condition under which the key applies ("" always)
  std::string with_key;     // the key it applies only with (only_with), or ""
  std::string file;         // where it is declared (relative to the source tree)
  std::string section() const { return key_section(name); }
  std::string key() const { return key_name(name); }
};

// A scene key, declared once at namespace scope; constructing it registers it.
class Key {
public:
  Key(std::string name, KeyDefault fallback, std::string description, KeyCondition when = {},
      std::source_location where = std::source_location::current());
  const std::string& name() const { return name_; }
  const KeyDefault& fallback() const { return fallback_; }
  const std::string& when() const { return when_; }

private:
  std::string name_;
  KeyDefault fallback_;
  std::string when_;
};

// Every declared key, in declaration order within a file (files in link order).
const std::vector<KeyInfo>& declared_keys();
const KeyInfo* find_declared_key(std::string_view name);

// A value on one line as the user wrote it: floats in their shortest round-trip form (0.3, not
// 0.29999999999999999), arrays in TOML style, long values cut to 60 characters.
std::string show_value(const toml::node& node);
// A number for a message (10 significant digits).
std::string show_number(double value);

// Typed access to the keys of `table`; every default used is written back, so that the table
// ends up holding every resolved key.
class Reader {
public:
  explicit Reader(toml::table& table) : table_(table) {}

  // Whether the key is given (in the file or by --set).
  bool has(const Key& key) const { return has(key.name()); }
  bool has(const std::string& name) const { return node(name) != nullptr; }
  bool has_section(const std::string& section) const { return table_.contains(section); }
  // The value of a given key as the user wrote it.
  std::string shown(const Key& key) const { return shown(key.name()); }
  std::string shown(const std::string& name) const;

  // Reads with the declared default; the overloads with `fallback` replace it (nullopt:
  // required here), for derived defaults and for keys required by one command only.
  double number(const Key& key);
  double number(const Key& key, std::optional<double> fallback);
  // An integer; an integral float (1e5, 200000.0) is taken as that integer (and recorded so).
  std::int64_t integer(const Key& key);
  std::int64_t integer(const Key& key, std::optional<std::int64_t> fallback);
  bool boolean(const Key& key);
  std::string string(const Key& key);
  std::string string(const Key& key, std::optional<std::string> fallback);
  // A flat array of `count` numbers.
  std::vector<double> numbers(const Key& key, std::size_t count);
  // An array of numbers of any length (the declared default, or `fallback` where given).
  std::vector<double> array(const Key& key,
                            std::optional<std::vector<double>> fallback = std::nullopt);
  // An array of strings of any length (the declared default when absent).
  std::vector<std::string> strings(const Key& key);
  // An array of `count` pairs [x, y]; a key declared with the default "zeros" gives zeros
  // (recorded as the string "zeros": n pairs of zeros would bloat the record).
  Eigen::Array2Xd points(const Key& key, int count);
  // An array of `count` numbers, zeros by default as for points().
  Eigen::ArrayXd scalars(const Key& key, int count);

  // Records a derived value (e.g. the default box) so that it appears in the resolved table.
  void record(const Key& key, const std::vector<double>& values);

  // InputError naming the key and the value unless `ok`.
  static void require(bool ok, const Key& key, double value, const std::string& allowed);
  static void require(bool ok, const std::string& name, double value, const std::string& allowed);
  // InputError for a given key that does not apply here: "only <key.when()>" unless `because`.
  void refuse_given(const Key& key, const std::string& because = "") const;

private:
  const toml::node* node(const std::string& name) const;
  template <class T> void set(const std::string& name, T&& value);
  toml::table& table_;
};

} // namespace granudiff
