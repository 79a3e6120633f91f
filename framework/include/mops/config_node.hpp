// A YAML-like configuration tree whose every node remembers the file, line and column it came
// from, so that errors found after composition (presets + experiment + overrides) still point at
// the exact place a user has to edit.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mops {

/// Where a configuration value came from. `line` and `column` are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;  ///< a path, or a description such as "command-line override 'seed=3'"
  int line = 0;
  int column = 0;
  /// "file:line:column", "file" when line is unknown, or "" when nothing is known.
  std::string ToString() const;
};

/// One node of a configuration tree: null, a scalar (kept as its source text), a sequence or an
/// ordered map. Scalars are typed only when a schema reads them.
class ConfigNode {
 public:
  enum class Type { kNull, kScalar, kSequence, kMap };
  struct Entry;

  // Defined below, where Entry is complete (clang instantiates the members' vectors eagerly).
  ConfigNode();
  ~ConfigNode();
  ConfigNode(const ConfigNode&);
  ConfigNode(ConfigNode&&) noexcept;
  ConfigNode& operator=(const ConfigNode&);
  ConfigNode& operator=(ConfigNode&&) noexcept;
  static ConfigNode Null(SourceLocation where = {});
  static ConfigNode Scalar(std::string text, SourceLocation where = {}, bool quoted = false);
  static ConfigNode Sequence(SourceLocation where = {});
  static ConfigNode Map(SourceLocation where = {});

  Type type() const { return type_; }
  bool IsNull() const { return type_ == Type::kNull; }
  bool IsScalar() const { return type_ == Type::kScalar; }
  bool IsSequence() const { return type_ == Type::kSequence; }
  bool IsMap() const { return type_ == Type::kMap; }
  /// "null", "scalar", "list" or "map", for messages.
  std::string_view TypeName() const;

  const SourceLocation& location() const { return location_; }
  void set_location(SourceLocation where) { location_ = std::move(where); }

  /// Scalar text (precondition: IsScalar()).
  const std::string& scalar() const { return scalar_; }
  /// True when the scalar was quoted in its source, i.e. it is meant as a string.
  bool quoted() const { return quoted_; }

  /// Sequence items (precondition: IsSequence()).
  const std::vector<ConfigNode>& items() const { return items_; }
  void Append(ConfigNode item) { items_.push_back(std::move(item)); }

  /// Map entries in source order (precondition: IsMap()).
  const std::vector<Entry>& entries() const { return entries_; }
  /// The value under `key`, or nullptr.
  const ConfigNode* Find(std::string_view key) const;
  ConfigNode* FindMutable(std::string_view key);
  const Entry* FindEntry(std::string_view key) const;
  /// Inserts or replaces `key` (keeps the position of an existing key).
  ConfigNode& Set(const std::string& key, ConfigNode value, SourceLocation key_location = {});
  /// Removes `key`; returns whether it was present.
  bool Erase(std::string_view key);

  /// Deep merge: maps merge key by key, anything else in `delta` replaces what is here.
  void MergeFrom(const ConfigNode& delta);

 private:
  Type type_ = Type::kNull;
  SourceLocation location_;
  std::string scalar_;
  bool quoted_ = false;
  std::vector<ConfigNode> items_;
  std::vector<Entry> entries_;
};

struct ConfigNode::Entry {
  std::string key;
  SourceLocation key_location;
  ConfigNode value;
};

inline ConfigNode::ConfigNode() = default;
inline ConfigNode::~ConfigNode() = default;
inline ConfigNode::ConfigNode(const ConfigNode&) = default;
inline ConfigNode::ConfigNode(ConfigNode&&) noexcept = default;
inline ConfigNode& ConfigNode::operator=(const ConfigNode&) = default;
inline ConfigNode& ConfigNode::operator=(ConfigNode&&) noexcept = default;

/// Parses YAML text. `source` names it in locations. Throws ConfigError on a syntax error or a
/// duplicate key, naming line and column.
ConfigNode ParseYaml(std::string_view text, const std::string& source);

/// Reads and parses a YAML file. Throws ConfigError naming the file when it cannot be read.
ConfigNode LoadYamlFile(const std::filesystem::path& path);

/// Block-style YAML text of a tree; quoted scalars stay quoted.
std::string ToYaml(const ConfigNode& node);

/// One-line flow-style YAML text of a tree, e.g. "[1, 2]" or "{a: 1}".
std::string ToFlowYaml(const ConfigNode& node);

}  // namespace mops
