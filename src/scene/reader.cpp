#include "src/scene/reader.hpp"

#include "src/core/errors.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granudiff {

namespace {

std::vector<KeyInfo>& registry() {
  static std::vector<KeyInfo> keys;
  return keys;
}

// A declaring file relative to the source tree: this file is <root>/src/scene/reader.cpp.
std::string relative_path(std::string file) {
  static const std::string root = [] {
    std::string self = std::source_location::current().file_name();
    const std::string tail = "src/scene/reader.cpp";
    return self.size() >= tail.size() &&
                   self.compare(self.size() - tail.size(), tail.size(), tail) == 0
               ? self.substr(0, self.size() - tail.size())
               : std::string();
  }();
  if (!root.empty() && file.rfind(root, 0) == 0) file.erase(0, root.size());
  return file;
}

std::string show_full(const toml::node& node) {
  if (auto v = node.value_exact<double>()) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, *v).ptr;
    return std::string(buffer, end);
  }
  if (auto v = node.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = node.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = node.value_exact<std::string>()) return "\"" + *v + "\"";
  if (const toml::array* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k)
      out += (k ? ", " : " ") + show_full((*a)[k]);
    return out + " ]";
  }
  return "{...}";
}

// A default as one would write it: 2e5, 5e-4 (not 2e+05, 5e-04).
std::string shortest(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  std::string s(buffer, end);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

} // namespace

std::string KeyDefault::text() const {
  if (!text_.empty()) return text_;
  struct Show {
    std::string operator()(std::monostate) const { return "-"; }
    std::string operator()(double v) const { return shortest(v); }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return v == "zeros" ? v : '"' + v + '"'; }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (std::size_t k = 0; k < v.size(); ++k)
        out += (k ? ", " : "") + shortest(v[k]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string out = "[";
      for (std::size_t k = 0; k < v.size(); ++k)
        out += (k ? ", \"" : "\"") + v[k] + '"';
      return out + "]";
    }
  };
  return std::visit(Show{}, value_);
}

Key::Key(std::string name, KeyDefault fallback, std::string description, KeyCondition when,
         std::source_location where)
    : name_(std::move(name)), fallback_(std::move(fallback)), when_(std::move(when.text)) {
  registry().push_back(KeyInfo{name_, fallback_.text(), std::move(description), when_,
                               std::move(when.with_key), relative_path(where.file_name())});
}

const std::vector<KeyInfo>& declared_keys() {
  return registry();
}

const KeyInfo* find_declared_key(std::string_view name) {
  for (const KeyInfo& k : registry())
    if (k.name == name) return &k;
  return nullptr;
}

std::string show_value(const toml::node& node) {
  std::string s = show_full(node);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string show_number(double value) {
  std::ostringstream v;
  v.precision(10);
  v << value;
  return v.str();
}

// ---- Reader ----------------------------------------------------------------------------------

const toml::node* Reader::node(const std::string& name) const {
  const toml::table* s = table_[key_section(name)].as_table();
  return s ? s->get(key_name(name)) : nullptr;
}

template <class T> void Reader::set(const std::string& name, T&& value) {
  auto [it, inserted] = table_.insert(key_section(name), toml::table{});
  it->second.as_table()->insert_or_assign(key_name(name), std::forward<T>(value));
}

std::string Reader::shown(const std::string& name) const {
  const toml::node* n = node(name);
  return n ? show_value(*n) : "(missing)";
}

namespace {
template <class T> std::optional<T> declared(const Key& key) {
  const auto& v = key.fallback().value();
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  if constexpr (std::is_same_v<T, double>) {
    if (auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  }
  if (auto* x = std::get_if<T>(&v)) return *x;
  throw std::logic_error("scene key " + key.name() + " is read with a type its default is not");
}
} // namespace

double Reader::number(const Key& key) {
  return number(key, declared<double>(key));
}

double Reader::number(const Key& key, std::optional<double> fallback) {
  const toml::node* n = node(key.name());
  if (!n) {
    if (!fallback) throw InputError(key.name(), "(missing)", "a number is required");
    set(key.name(), *fallback);
    return *fallback;
  }
  if (auto v = n->value_exact<double>()) return *v;
  if (auto v = n->value_exact<std::int64_t>()) return static_cast<double>(*v);
  throw InputError(key.name(), show_value(*n), "must be a number");
}

std::int64_t Reader::integer(const Key& key) {
  return integer(key, declared<std::int64_t>(key));
}

std::int64_t Reader::integer(const Key& key, std::optional<std::int64_t> fallback) {
  const toml::node* n = node(key.name());
  if (!n) {
    if (!fallback) throw InputError(key.name(), "(missing)", "an integer is required");
    set(key.name(), *fallback);
    return *fallback;
  }
  if (auto v = n->value_exact<std::int64_t>()) return *v;
  if (auto v = n->value_exact<double>()) {
    // 1e5 or 200000.0: an integral float in the range of int64 is that integer. 2^63 is the
    // first double beyond it.
    if (std::isfinite(*v) && std::floor(*v) == *v && std::abs(*v) < 9.2233720368547758e18) {
      const auto i = static_cast<std::int64_t>(*v);
      set(key.name(), i); // recorded as the integer it is
      return i;
    }
    throw InputError(key.name(), show_value(*n), "must be an integer");
  }
  throw InputError(key.name(), show_value(*n), "must be an integer");
}

bool Reader::boolean(const Key& key) {
  const toml::node* n = node(key.name());
  if (!n) {
    const auto fallback = declared<bool>(key);
    if (!fallback) throw InputError(key.name(), "(missing)", "true or false is required");
    set(key.name(), *fallback);
    return *fallback;
  }
  if (auto v = n->value_exact<bool>()) return *v;
  throw InputError(key.name(), show_value(*n), "must be true or false");
}

std::string Reader::string(const Key& key) {
  return string(key, declared<std::string>(key));
}

std::string Reader::string(const Key& key, std::optional<std::string> fallback) {
  const toml::node* n = node(key.name());
  if (!n) {
    if (!fallback) throw InputError(key.name(), "(missing)", "a string is required");
    set(key.name(), *fallback);
    return *fallback;
  }
  if (auto v = n->value_exact<std::string>()) return *v;
  throw InputError(key.name(), show_value(*n), "must be a string");
}

std::vector<double> Reader::numbers(const Key& key, std::size_t count) {
  const toml::node* n = node(key.name());
  const std::string what = "must be an array of " + std::to_string(count) + " numbers";
  if (!n) {
    const auto fallback = declared<std::vector<double>>(key);
    if (!fallback) throw InputError(key.name(), "(missing)", what);
    record(key, *fallback);
    return *fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != count) throw InputError(key.name(), show_value(*n), what);
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value<double>())
      out.push_back(*v);
    else
      throw InputError(key.name(), show_value(*n), what);
  }
  return out;
}

std::vector<double> Reader::array(const Key& key, std::optional<std::vector<double>> fallback) {
  const toml::node* n = node(key.name());
  const std::string what = "must be an array of numbers";
  if (!n) {
    if (!fallback) fallback = declared<std::vector<double>>(key);
    if (!fallback) throw InputError(key.name(), "(missing)", what);
    record(key, *fallback);
    return *fallback;
  }
  const toml::array* a = n->as_array();
  if (!a) throw InputError(key.name(), show_value(*n), what);
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value<double>())
      out.push_back(*v);
    else
      throw InputError(key.name(), show_value(*n), what);
  }
  return out;
}

std::vector<std::string> Reader::strings(const Key& key) {
  const toml::node* n = node(key.name());
  const std::string what = "must be an array of strings";
  if (!n) {
    const auto fallback = declared<std::vector<std::string>>(key);
    if (!fallback) throw InputError(key.name(), "(missing)", what);
    toml::array a;
    for (const std::string& x : *fallback)
      a.push_back(x);
    set(key.name(), std::move(a));
    return *fallback;
  }
  const toml::array* a = n->as_array();
  if (!a) throw InputError(key.name(), show_value(*n), what);
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value_exact<std::string>())
      out.push_back(*v);
    else
      throw InputError(key.name(), show_value(*n), what);
  }
  return out;
}

namespace {
bool zeros_default(const Key& key) {
  const auto* s = std::get_if<std::string>(&key.fallback().value());
  return s && *s == "zeros";
}
} // namespace

Eigen::Array2Xd Reader::points(const Key& key, int count) {
  const toml::node* n = node(key.name());
  const std::string what = "must be an array of " + std::to_string(count) + " pairs [x, y]";
  if (!n) {
    if (!zeros_default(key)) throw InputError(key.name(), "(missing)", what);
    set(key.name(), std::string("zeros"));
    return Eigen::Array2Xd::Zero(2, count);
  }
  const toml::array* a = n->as_array();
  if (!a || static_cast<int>(a->size()) != count)
    throw InputError(key.name(), show_value(*n), what);
  Eigen::Array2Xd out(2, count);
  for (int i = 0; i < count; ++i) {
    const toml::array* p = (*a)[i].as_array();
    std::optional<double> x, y;
    if (p && p->size() == 2) x = (*p)[0].value<double>(), y = (*p)[1].value<double>();
    if (!x || !y)
      throw InputError(key.name() + "[" + std::to_string(i) + "]", show_value((*a)[i]), what);
    out(0, i) = *x;
    out(1, i) = *y;
  }
  return out;
}

Eigen::ArrayXd Reader::scalars(const Key& key, int count) {
  const toml::node* n = node(key.name());
  const std::string what = "must be an array of " + std::to_string(count) + " numbers";
  if (!n) {
    if (!zeros_default(key)) throw InputError(key.name(), "(missing)", what);
    set(key.name(), std::string("zeros"));
    return Eigen::ArrayXd::Zero(count);
  }
  const toml::array* a = n->as_array();
  if (!a || static_cast<int>(a->size()) != count)
    throw InputError(key.name(), show_value(*n), what);
  Eigen::ArrayXd out(count);
  for (int i = 0; i < count; ++i) {
    auto v = (*a)[i].value<double>();
    if (!v) throw InputError(key.name(), show_value(*n), what);
    out[i] = *v;
  }
  return out;
}

void Reader::record(const Key& key, const std::vector<double>& values) {
  toml::array a;
  for (double x : values)
    a.push_back(x);
  set(key.name(), std::move(a));
}

void Reader::require(bool ok, const Key& key, double value, const std::string& allowed) {
  require(ok, key.name(), value, allowed);
}

void Reader::require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (!ok) throw InputError(name, show_number(value), allowed);
}

void Reader::refuse_given(const Key& key, const std::string& because) const {
  if (!has(key)) return;
  throw InputError(key.name(), shown(key), because.empty() ? "only " + key.when() : because);
}

} // namespace granudiff
