// Configuration files: a YAML document flattened to dotted keys ("ig.angular_step_deg"), so that a
// file given with --config overrides the defaults key by key and an unknown key is an error.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace vantage::io {

/// A flat view of a YAML mapping: nested maps become dotted keys, scalars keep their text,
/// sequences of scalars are kept as lists.
/// \note Threading guarantees: a value type; const access is thread-safe.
class ConfigTree {
 public:
  /// Parses a YAML file. Throws vantage::FileError when it cannot be read and vantage::InputError
  /// (with line and column) when it is not YAML or not a mapping at its root.
  [[nodiscard]] static ConfigTree fromFile(const std::string& path);
  /// Parses YAML text; `origin` names it in error messages.
  [[nodiscard]] static ConfigTree fromString(const std::string& text, const std::string& origin = "<string>");

  [[nodiscard]] bool has(const std::string& key) const { return scalars_.count(key) || lists_.count(key); }
  [[nodiscard]] std::vector<std::string> keys() const;

  /// Typed reads; each throws vantage::InputError naming the key and origin when the text does not
  /// parse as the type. The `*Or` forms return the fallback when the key is absent.
  [[nodiscard]] double getDouble(const std::string& key) const;
  [[nodiscard]] long getInt(const std::string& key) const;
  [[nodiscard]] bool getBool(const std::string& key) const;
  [[nodiscard]] std::string getString(const std::string& key) const;
  [[nodiscard]] std::vector<double> getDoubles(const std::string& key) const;

  /// Marks a key as understood by the caller; unknownKeys() lists those never marked.
  void markUsed(const std::string& key) const { used_.insert({key, true}); }
  [[nodiscard]] std::vector<std::string> unknownKeys() const;
  [[nodiscard]] const std::string& origin() const noexcept { return origin_; }

 private:
  std::string origin_;
  std::map<std::string, std::string> scalars_;
  std::map<std::string, std::vector<std::string>> lists_;
  mutable std::map<std::string, bool> used_;
};

}  // namespace vantage::io
