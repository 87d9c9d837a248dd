#include "src/run/checkpoint.hpp"

#include "src/core/errors.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace granudiff {

void save_state(const State& s, const std::function<void(const Archive&)>& sink) {
  const auto one = [&sink](auto put) {
    Archive a;
    put(a);
    sink(a);
  };
  one([&](Archive& a) {
    a.put_real("time", s.time);
    a.put_int("step", s.step);
  });
  one([&](Archive& a) { a.put_array("position", s.position); });
  one([&](Archive& a) { a.put_array("velocity", s.velocity); });
  one([&](Archive& a) { a.put_array("omega", s.omega); });
  one([&](Archive& a) {
    std::vector<std::int64_t> pairs;
    pairs.reserve(2 * s.pairs.size());
    for (const Pair& p : s.pairs)
      pairs.push_back(p.i), pairs.push_back(p.j);
    a.put_ints("pairs", std::move(pairs));
  });
  one([&](Archive& a) { a.put_reals("history", s.history); });
}

State load_state(const Archive& a) {
  State s;
  s.time = a.get_real("time");
  s.step = a.get_int("step");
  a.get_array("position", s.position, 2);
  a.get_array("velocity", s.velocity, 2);
  a.get_array("omega", s.omega);
  const auto& pairs = a.get_ints("pairs");
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2)
    s.pairs.push_back(
        {static_cast<std::int32_t>(pairs[k]), static_cast<std::int32_t>(pairs[k + 1])});
  s.history = a.get_reals("history");
  if (s.velocity.cols() != s.position.cols() || s.omega.size() != s.position.cols())
    throw std::runtime_error("checkpoint state: arrays of different sizes");
  return s;
}

std::string scene_text(const toml::table& resolved) {
  std::ostringstream out;
  out << toml::toml_formatter(resolved);
  return out.str();
}

namespace {
std::map<std::string, std::string> flatten(const toml::table& t) {
  std::map<std::string, std::string> out;
  for (auto&& [section, node] : t) {
    const toml::table* s = node.as_table();
    if (!s) continue;
    for (auto&& [name, value] : *s) {
      std::ostringstream v;
      if (const toml::array* a = value.as_array())
        v << toml::toml_formatter(*a);
      else
        v << toml::toml_formatter(toml::table{{"v", value}});
      out[std::string(section.str()) + "." + std::string(name.str())] = v.str();
    }
  }
  return out;
}

std::string clean(std::string v) {
  if (v.rfind("v = ", 0) == 0) v = v.substr(4);
  while (!v.empty() && (v.back() == '\n' || v.back() == ' '))
    v.pop_back();
  if (v.size() > 40) v = v.substr(0, 37) + "...";
  return v;
}
} // namespace

double checkpoint_dt(const std::string& checkpoint_scene) {
  return toml::parse(checkpoint_scene)["integrator"]["dt"].value_or(std::nan(""));
}

bool scene_has_key(const std::string& checkpoint_scene, const std::string& key) {
  try {
    const toml::table t = toml::parse(checkpoint_scene);
    return t.at_path(key).node() != nullptr;
  } catch (const toml::parse_error&) {
    return false;
  }
}

void require_same_scene(const std::string& checkpoint_scene, const toml::table& resolved,
                        const std::string& path, const std::set<std::string>& may_differ) {
  if (checkpoint_scene == scene_text(resolved)) return;
  toml::table old;
  try {
    old = toml::parse(checkpoint_scene);
  } catch (const toml::parse_error&) {
    throw InputError("--resume", path, "holds a scene that cannot be read");
  }
  auto a = flatten(old), b = flatten(resolved);
  for (const std::string& k : may_differ)
    a.erase(k), b.erase(k);
  if (a == b) return;
  std::string key, was = "(absent)", now = "(absent)";
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end() || it->second != v) {
      key = k, was = clean(v), now = it == b.end() ? "(absent)" : clean(it->second);
      break;
    }
  }
  if (key.empty())
    for (const auto& [k, v] : b)
      if (!a.count(k)) {
        key = k, now = clean(v);
        break;
      }
  throw InputError("--resume", path,
                   "was written for another scene: " + key + " is " + was + " there and " + now +
                       " here (resume with the scene and --set options of the interrupted run)");
}

} // namespace granudiff
