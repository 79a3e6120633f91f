#include "mops/config_node.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "mops/error.hpp"

namespace mops {

std::string SourceLocation::ToString() const {
  if (file.empty() && line == 0) return {};
  std::string out = file.empty() ? std::string("<unknown>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

ConfigNode ConfigNode::Null(SourceLocation where) {
  ConfigNode n;
  n.location_ = std::move(where);
  return n;
}

ConfigNode ConfigNode::Scalar(std::string text, SourceLocation where, bool quoted) {
  ConfigNode n;
  n.type_ = Type::kScalar;
  n.scalar_ = std::move(text);
  n.quoted_ = quoted;
  n.location_ = std::move(where);
  return n;
}

ConfigNode ConfigNode::Sequence(SourceLocation where) {
  ConfigNode n;
  n.type_ = Type::kSequence;
  n.location_ = std::move(where);
  return n;
}

ConfigNode ConfigNode::Map(SourceLocation where) {
  ConfigNode n;
  n.type_ = Type::kMap;
  n.location_ = std::move(where);
  return n;
}

std::string_view ConfigNode::TypeName() const {
  switch (type_) {
    case Type::kNull: return "null";
    case Type::kScalar: return "scalar";
    case Type::kSequence: return "list";
    case Type::kMap: return "map";
  }
  return "?";
}

const ConfigNode::Entry* ConfigNode::FindEntry(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const ConfigNode* ConfigNode::Find(std::string_view key) const {
  const Entry* e = FindEntry(key);
  return e ? &e->value : nullptr;
}

ConfigNode* ConfigNode::FindMutable(std::string_view key) {
  for (Entry& e : entries_) {
    if (e.key == key) return &e.value;
  }
  return nullptr;
}

ConfigNode& ConfigNode::Set(const std::string& key, ConfigNode value, SourceLocation key_location) {
  if (type_ != Type::kMap) {
    *this = Map(location_);
  }
  for (Entry& e : entries_) {
    if (e.key == key) {
      e.value = std::move(value);
      if (!key_location.file.empty()) e.key_location = std::move(key_location);
      return e.value;
    }
  }
  entries_.push_back(Entry{key, std::move(key_location), std::move(value)});
  return entries_.back().value;
}

bool ConfigNode::Erase(std::string_view key) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->key == key) {
      entries_.erase(it);
      return true;
    }
  }
  return false;
}

void ConfigNode::MergeFrom(const ConfigNode& delta) {
  if (type_ == Type::kMap && delta.type_ == Type::kMap) {
    for (const Entry& e : delta.entries_) {
      ConfigNode* mine = FindMutable(e.key);
      if (mine != nullptr) {
        mine->MergeFrom(e.value);
        // The key now stands where the delta wrote it.
        for (Entry& own : entries_) {
          if (own.key == e.key) own.key_location = e.key_location;
        }
      } else {
        entries_.push_back(e);
      }
    }
    return;
  }
  *this = delta;
}

namespace {

SourceLocation At(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return SourceLocation{source, 0, 0};
  return SourceLocation{source, mark.line + 1, mark.column + 1};
}

// What a document may expand to: YAML aliases let a few lines stand for billions of nodes ("billion
// laughs"), and nesting costs stack. Configs and transcripts are far below both.
constexpr std::size_t kMaxNodes = 200000;
constexpr int kMaxDepth = 200;

ConfigNode Convert(const YAML::Node& node, const std::string& source, std::size_t* budget, int depth) {
  const SourceLocation where = At(source, node.Mark());
  if (*budget == 0) {
    throw ConfigError(where, "the document expands to more than " + std::to_string(kMaxNodes) +
                                 " values (nested YAML aliases?); refused");
  }
  --*budget;
  if (depth > kMaxDepth) throw ConfigError(where, "the document is nested deeper than " + std::to_string(kMaxDepth) + " levels");
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return ConfigNode::Null(where);
    case YAML::NodeType::Scalar:
      // yaml-cpp tags plain scalars "?" and quoted ones "!".
      return ConfigNode::Scalar(node.Scalar(), where, node.Tag() == "!");
    case YAML::NodeType::Sequence: {
      ConfigNode seq = ConfigNode::Sequence(where);
      for (const YAML::Node& item : node) seq.Append(Convert(item, source, budget, depth + 1));
      return seq;
    }
    case YAML::NodeType::Map: {
      ConfigNode map = ConfigNode::Map(where);
      for (const auto& kv : node) {
        const SourceLocation key_where = At(source, kv.first.Mark());
        if (!kv.first.IsScalar()) {
          throw ConfigError(key_where, "map keys must be plain words");
        }
        const std::string key = kv.first.Scalar();
        if (const ConfigNode::Entry* prior = map.FindEntry(key)) {
          throw ConfigError(key_where, "duplicate key '" + key + "' (first given at " +
                                           prior->key_location.ToString() + ")");
        }
        map.Set(key, Convert(kv.second, source, budget, depth + 1), key_where);
      }
      return map;
    }
  }
  return ConfigNode::Null(where);
}

bool NeedsQuotes(const std::string& s) {
  if (s.empty()) return true;
  static const char* kSpecial = "{}[],&*#|<>=!%@`'\"";
  if (std::string_view(kSpecial).find(s.front()) != std::string_view::npos) return true;
  // '-', '?' and ':' start a YAML indicator only when followed by a space (or alone): -4 is a number.
  if ((s.front() == '-' || s.front() == '?' || s.front() == ':') && (s.size() == 1 || s[1] == ' ')) return true;
  if (s.front() == ' ' || s.back() == ' ') return true;
  if (s.find(": ") != std::string::npos || s.find(" #") != std::string::npos) return true;
  return s.find('\n') != std::string::npos;
}

void Emit(YAML::Emitter& out, const ConfigNode& node) {
  switch (node.type()) {
    case ConfigNode::Type::kNull:
      out << YAML::Null;
      break;
    case ConfigNode::Type::kScalar:
      if (node.quoted() || NeedsQuotes(node.scalar())) {
        out << YAML::DoubleQuoted << node.scalar();
      } else {
        out << node.scalar();
      }
      break;
    case ConfigNode::Type::kSequence:
      out << YAML::BeginSeq;
      for (const ConfigNode& item : node.items()) Emit(out, item);
      out << YAML::EndSeq;
      break;
    case ConfigNode::Type::kMap:
      out << YAML::BeginMap;
      for (const ConfigNode::Entry& e : node.entries()) {
        out << YAML::Key << e.key << YAML::Value;
        Emit(out, e.value);
      }
      out << YAML::EndMap;
      break;
  }
}

// Lists of scalars read best on one line; maps and nested lists stay in block style.
void EmitReadable(YAML::Emitter& out, const ConfigNode& node) {
  if (node.IsSequence()) {
    bool all_scalars = true;
    for (const ConfigNode& item : node.items()) all_scalars &= !item.IsMap() && !item.IsSequence();
    if (all_scalars) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const ConfigNode& item : node.items()) EmitReadable(out, item);
    out << YAML::EndSeq;
    return;
  }
  if (node.IsMap()) {
    if (node.entries().empty()) out << YAML::Flow;
    out << YAML::BeginMap;
    for (const ConfigNode::Entry& e : node.entries()) {
      out << YAML::Key << e.key << YAML::Value;
      EmitReadable(out, e.value);
    }
    out << YAML::EndMap;
    return;
  }
  Emit(out, node);
}

}  // namespace

ConfigNode ParseYaml(std::string_view text, const std::string& source) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    std::size_t budget = kMaxNodes;
    return Convert(root, source, &budget, 0);
  } catch (const YAML::Exception& e) {
    throw ConfigError(At(source, e.mark), "YAML syntax error: " + e.msg);
  }
}

ConfigNode LoadYamlFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(SourceLocation{path.string(), 0, 0}, "is a directory, not a YAML file");
  }
  if (!std::filesystem::exists(path, ec)) {
    throw ConfigError(SourceLocation{path.string(), 0, 0}, "no such file");
  }
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxBytes) {
    throw ConfigError(SourceLocation{path.string(), 0, 0},
                      "is " + std::to_string(size) + " bytes; a YAML file may have at most " + std::to_string(kMaxBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(SourceLocation{path.string(), 0, 0},
                      "cannot read the file (does it exist? is it readable?)");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ParseYaml(buffer.str(), path.string());
}

std::string ToYaml(const ConfigNode& node) {
  YAML::Emitter out;
  out.SetIndent(2);
  EmitReadable(out, node);
  std::string text = out.c_str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

std::string ToFlowYaml(const ConfigNode& node) {
  YAML::Emitter out;
  out << YAML::Flow;
  Emit(out, node);
  return out.c_str();
}

}  // namespace mops
