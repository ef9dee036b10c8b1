#pragma once
#include <string>

namespace YAML {
class Node;
}

namespace plcbc {

/// Throws InputError("ORIGIN: duplicate key 'a.b' (lines L1 and L2)") if any mapping in `node`,
/// at any depth, repeats a key. yaml-cpp keeps both entries and a lookup returns the first one
/// while iteration applies both, so a repeated key would otherwise be silently resolved.
void reject_duplicate_keys(const YAML::Node& node, const std::string& origin);

}  // namespace plcbc

namespace plcbc {

/// The first field (dotted path, e.g. "off_policy.actor_lr") whose value differs between two
/// YAML documents, with both values ("(absent)" where a field is missing); empty `field` if
/// they agree on every field. Values are compared as written (scalars as text).
struct FieldDifference {
  std::string field, first, second;
  bool any() const { return !field.empty(); }
};
FieldDifference first_difference(const std::string& yaml_a, const std::string& yaml_b);

}  // namespace plcbc
