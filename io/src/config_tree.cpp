// ConfigTree: YAML (yaml-cpp) flattened to dotted keys.
#include "vantage/io/config_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, std::string>& scalars,
             std::map<std::string, std::vector<std::string>>& lists, const std::string& origin) {
  for (const auto& kv : node) {
    // A key that is itself a list or a mapping ("? [a, b]: 1", "{[x]: 1}") has no dotted name;
    // as<std::string>() would throw yaml-cpp's own exception past every caller.
    if (!kv.first.IsScalar())
      throw InputError(origin + ": a key " + (prefix.empty() ? "" : "under '" + prefix + "' ") +
                       "is a list or a mapping, expected a name (line " +
                       std::to_string(kv.first.Mark().line + 1) + ")");
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (v.IsMap()) {
      flatten(v, key, scalars, lists, origin);
    } else if (v.IsSequence()) {
      std::vector<std::string> items;
      for (const auto& item : v) {
        if (!item.IsScalar()) throw InputError(origin + ": '" + key + "' must be a list of numbers or words");
        items.push_back(item.Scalar());
      }
      lists[key] = items;
    } else if (v.IsScalar()) {
      scalars[key] = v.Scalar();
    } else {
      throw InputError(origin + ": '" + key + "' has no value");
    }
  }
}

double toDouble(const std::string& text, const std::string& key, const std::string& origin) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(origin + ": '" + key + "' must be a finite number, got '" + text + "'");
  return v;
}

}  // namespace

ConfigTree ConfigTree::fromString(const std::string& text, const std::string& origin) {
  ConfigTree tree;
  tree.origin_ = origin;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + "): " + e.msg);
  }
  if (root.IsNull()) return tree;  // an empty file overrides nothing
  if (!root.IsMap())
    throw InputError(origin + ": the configuration must be a YAML mapping of keys to values");
  flatten(root, "", tree.scalars_, tree.lists_, origin);
  return tree;
}

ConfigTree ConfigTree::fromFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open configuration file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromString(ss.str(), path);
}

std::vector<std::string> ConfigTree::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : scalars_) out.push_back(kv.first);
  for (const auto& kv : lists_) out.push_back(kv.first);
  return out;
}

std::string ConfigTree::getString(const std::string& key) const {
  const auto it = scalars_.find(key);
  if (it == scalars_.end()) {
    if (lists_.count(key)) throw InputError(origin_ + ": '" + key + "' must be a single value, got a list");
    throw InputError(origin_ + ": missing key '" + key + "'");
  }
  markUsed(key);
  return it->second;
}

double ConfigTree::getDouble(const std::string& key) const {
  return toDouble(getString(key), key, origin_);
}

long ConfigTree::getInt(const std::string& key) const {
  const std::string text = getString(key);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw InputError(origin_ + ": '" + key + "' must be an integer, got '" + text + "'");
  return v;
}

bool ConfigTree::getBool(const std::string& key) const {
  const std::string t = getString(key);
  if (t == "true" || t == "True" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "False" || t == "no" || t == "off") return false;
  throw InputError(origin_ + ": '" + key + "' must be true or false, got '" + t + "'");
}

std::vector<double> ConfigTree::getDoubles(const std::string& key) const {
  const auto it = lists_.find(key);
  if (it == lists_.end()) {
    if (scalars_.count(key)) throw InputError(origin_ + ": '" + key + "' must be a list, got a single value");
    throw InputError(origin_ + ": missing list '" + key + "'");
  }
  markUsed(key);
  std::vector<double> out;
  for (const auto& s : it->second) out.push_back(toDouble(s, key, origin_));
  return out;
}

std::vector<std::string> ConfigTree::unknownKeys() const {
  std::vector<std::string> out;
  for (const auto& k : keys())
    if (!used_.count(k)) out.push_back(k);
  return out;
}

}  // namespace vantage::io
