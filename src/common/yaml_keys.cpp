#include "common/yaml_keys.h"

#include <yaml-cpp/yaml.h>

#include <map>

#include "common/errors.h"

namespace plcbc {
namespace {

void check(const YAML::Node& node, const std::string& origin, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check(node[i], origin, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;  // key -> 1-based line of its first occurrence
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    const std::string full = path.empty() ? key : path + "." + key;
    const int line = kv.first.Mark().line + 1;
    const auto [it, fresh] = seen.emplace(key, line);
    if (!fresh)
      throw InputError(origin + ": duplicate key '" + full + "' (lines " +
                       std::to_string(it->second) + " and " + std::to_string(line) + ")");
    check(kv.second, origin, full);
  }
}

/// Every leaf of `node` as path -> text (a sequence of scalars is one leaf, in flow style).
void flatten(const YAML::Node& node, const std::string& path,
             std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      flatten(kv.second, path.empty() ? key : path + "." + key, out);
    }
    return;
  }
  if (node.IsScalar()) {
    out[path] = node.Scalar();
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  out[path] = e.c_str();
}

std::map<std::string, std::string> leaves(const std::string& text) {
  std::map<std::string, std::string> out;
  try {
    flatten(YAML::Load(text), "", out);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("malformed YAML: ") + e.what());
  }
  return out;
}

}  // namespace

FieldDifference first_difference(const std::string& yaml_a, const std::string& yaml_b) {
  const auto a = leaves(yaml_a), b = leaves(yaml_b);
  const std::string absent = "(absent)";
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end()) return {k, v, absent};
    if (it->second != v) return {k, v, it->second};
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) return {k, absent, v};
  return {};
}

void reject_duplicate_keys(const YAML::Node& node, const std::string& origin) {
  check(node, origin, "");
}

}  // namespace plcbc
