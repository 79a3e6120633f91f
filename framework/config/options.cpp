#include "mops/options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mops/suggest.hpp"

namespace mops {
namespace {

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  // Shortest text that reads back as the same double.
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) return std::to_string(v);
  std::string text(buffer, end);
  return text;
}

std::string KeyPath(const OptionsContext& ctx, const OptionSpec& spec) {
  return ctx.path.empty() ? spec.name : ctx.path + "." + spec.name;
}

std::string Owner(const OptionsContext& ctx) {
  return ctx.owner.empty() ? std::string() : " (" + ctx.owner + ")";
}

void Fail(detail::Diagnostics& out, const ConfigNode& node, const OptionsContext& ctx,
          const OptionSpec& spec, const std::string& what) {
  out.push_back(Diagnostic{node.location(), "'" + KeyPath(ctx, spec) + "'" + Owner(ctx) + ": " + what});
}

std::string Shown(const ConfigNode& node) {
  if (node.IsScalar()) return "'" + node.scalar() + "'";
  return "a " + std::string(node.TypeName());
}

bool ParseDouble(const std::string& text, double* out) {
  std::string t = text;
  if (t == ".inf" || t == "inf" || t == "+.inf" || t == "+inf" || t == ".Inf") {
    *out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (t == "-.inf" || t == "-inf" || t == "-.Inf") {
    *out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (!t.empty() && t.front() == '+') t.erase(0, 1);
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(begin, end, *out);
  return ec == std::errc() && ptr == end && !t.empty();
}

bool ParseInt(const std::string& text, std::int64_t* out) {
  std::string t = text;
  if (!t.empty() && t.front() == '+') t.erase(0, 1);
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, *out);
  return ec == std::errc() && ptr == end && !t.empty();
}

void CheckRange(double v, const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
                detail::Diagnostics& out) {
  const bool below = spec.minimum && (spec.exclusive_minimum ? v <= *spec.minimum : v < *spec.minimum);
  const bool above = spec.maximum && (spec.exclusive_maximum ? v >= *spec.maximum : v > *spec.maximum);
  if (below || above || std::isnan(v)) {
    Fail(out, node, ctx, spec, "value " + FormatNumber(v) + " is out of range; allowed: " + spec.RangeText());
  }
}

bool ReadNumberNode(const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
                    detail::Diagnostics& out, double* value) {
  if (!node.IsScalar() || node.quoted() || !ParseDouble(node.scalar(), value)) {
    Fail(out, node, ctx, spec, "expected a number, got " + Shown(node) + (node.quoted() ? " (quoted)" : ""));
    return false;
  }
  if (!std::isfinite(*value)) {  // no option means anything by an infinite or NaN value
    Fail(out, node, ctx, spec, "expected a finite number, got " + Shown(node));
    return false;
  }
  return true;
}

bool ReadIntNode(const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
                 detail::Diagnostics& out, std::int64_t* value) {
  if (!node.IsScalar() || node.quoted() || !ParseInt(node.scalar(), value)) {
    Fail(out, node, ctx, spec, "expected an integer, got " + Shown(node) + (node.quoted() ? " (quoted)" : ""));
    return false;
  }
  return true;
}

bool ReadStringNode(const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
                    detail::Diagnostics& out, std::string* value) {
  if (!node.IsScalar()) {
    Fail(out, node, ctx, spec, "expected a string, got " + Shown(node));
    return false;
  }
  if (!spec.choices.empty()) {
    bool found = false;
    for (const std::string& c : spec.choices) found |= c == node.scalar();
    if (!found) {
      Fail(out, node, ctx, spec, "'" + node.scalar() + "' is not allowed; allowed: " +
                                     JoinNames(spec.choices) + "." +
                                     DidYouMean(node.scalar(), spec.choices));
      return false;
    }
  }
  *value = node.scalar();
  return true;
}

template <class V, class ReadOne>
void ReadList(const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
              detail::Diagnostics& out, std::vector<V>* value, ReadOne read_one) {
  if (!node.IsSequence()) {
    Fail(out, node, ctx, spec, "expected a list, got " + Shown(node));
    return;
  }
  std::vector<V> result;
  const std::size_t before = out.size();
  for (const ConfigNode& item : node.items()) {
    V v{};
    if (read_one(item, &v)) result.push_back(v);
  }
  if (out.size() == before) *value = std::move(result);
}

}  // namespace

std::string OptionSpec::TypeText() const {
  std::string t;
  switch (type) {
    case OptionType::kBool: t = "bool"; break;
    case OptionType::kInt: t = "int"; break;
    case OptionType::kDouble: t = "double"; break;
    case OptionType::kString: t = "string"; break;
    case OptionType::kPath: t = "path"; break;
    case OptionType::kDoubleList: t = "list of double"; break;
    case OptionType::kIntList: t = "list of int"; break;
    case OptionType::kStringList: t = "list of string"; break;
    case OptionType::kSection: t = "section"; break;
  }
  if (nullable) t += " or null";
  return t;
}

std::string OptionSpec::RangeText() const {
  if (!choices.empty()) return "one of: " + JoinNames(choices);
  if (must_exist) return "must exist";
  if (!minimum && !maximum) return {};
  std::string r = minimum ? (exclusive_minimum ? "(" : "[") + FormatNumber(*minimum) : "(-inf";
  r += ", ";
  r += maximum ? FormatNumber(*maximum) + (exclusive_maximum ? ")" : "]") : "inf)";
  return r;
}

const OptionSpec* OptionsSchema::Find(std::string_view name) const {
  for (const OptionSpec& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::vector<std::string> OptionsSchema::Names() const {
  std::vector<std::string> names;
  for (const OptionSpec& f : fields) names.push_back(f.name);
  return names;
}

namespace detail {

void ReadFields(const BoundSchema& bound, void* object, const ConfigNode* node,
                const OptionsContext& ctx, Diagnostics& out,
                const std::vector<std::string>& ignored_keys) {
  const OptionsSchema& schema = *bound.schema;
  const std::string where_text = ctx.path.empty() ? std::string("the top level") : "'" + ctx.path + "'";
  if (node != nullptr && !node->IsNull() && !node->IsMap()) {
    out.push_back(Diagnostic{node->location(), where_text + Owner(ctx) + ": expected a map of options, got " +
                                                   Shown(*node)});
    return;
  }
  const std::size_t before = out.size();
  if (node != nullptr && node->IsMap()) {
    for (const ConfigNode::Entry& e : node->entries()) {
      bool ignored = false;
      for (const std::string& k : ignored_keys) ignored |= k == e.key;
      if (ignored || schema.Find(e.key) != nullptr) continue;
      std::vector<std::string> valid = schema.Names();
      valid.insert(valid.end(), ignored_keys.begin(), ignored_keys.end());
      std::string message = "unknown key '" + e.key + "' in " + where_text + Owner(ctx) + ".";
      message += DidYouMean(e.key, valid);
      message += " Valid keys: " + JoinNames(valid) + ".";
      out.push_back(Diagnostic{e.key_location, message});
    }
  }
  for (std::size_t i = 0; i < schema.fields.size(); ++i) {
    const OptionSpec& spec = schema.fields[i];
    const ConfigNode* value = (node != nullptr && node->IsMap()) ? node->Find(spec.name) : nullptr;
    if (value == nullptr) {
      if (spec.required) {
        const SourceLocation at = (node != nullptr && !node->location().file.empty()) ? node->location() : ctx.where;
        out.push_back(Diagnostic{at, "missing required key '" + KeyPath(ctx, spec) + "'" + Owner(ctx) +
                                         ": " + spec.description});
      }
      continue;
    }
    if (spec.type == OptionType::kSection && value->IsNull()) continue;
    bound.bindings[i].read(object, *value, spec, ctx, out);
  }
  if (out.size() == before && bound.validate) {
    OptionChecks checks;
    bound.validate(object, checks);
    for (const auto& [field, message] : checks.failures()) {
      const ConfigNode* value = (node != nullptr && node->IsMap()) ? node->Find(field) : nullptr;
      const SourceLocation at = value ? value->location() : (node ? node->location() : ctx.where);
      const std::string key = ctx.path.empty() ? field : ctx.path + "." + field;
      out.push_back(Diagnostic{at, "'" + key + "'" + Owner(ctx) + ": " + message});
    }
  }
}

ConfigNode WriteFields(const BoundSchema& bound, const void* object) {
  ConfigNode map = ConfigNode::Map();
  for (std::size_t i = 0; i < bound.schema->fields.size(); ++i) {
    map.Set(bound.schema->fields[i].name, bound.bindings[i].write(object));
  }
  return map;
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               bool* out) {
  static const std::vector<std::string> kTrue = {"true", "True", "TRUE", "yes", "Yes", "on", "On"};
  static const std::vector<std::string> kFalse = {"false", "False", "FALSE", "no", "No", "off", "Off"};
  if (n.IsScalar() && !n.quoted()) {
    for (const std::string& t : kTrue) {
      if (n.scalar() == t) { *out = true; return; }
    }
    for (const std::string& f : kFalse) {
      if (n.scalar() == f) { *out = false; return; }
    }
  }
  Fail(d, n, c, s, "expected true or false, got " + Shown(n));
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::int64_t* out) {
  std::int64_t v = 0;
  if (!ReadIntNode(n, s, c, d, &v)) return;
  const std::size_t before = d.size();
  CheckRange(static_cast<double>(v), n, s, c, d);
  if (d.size() == before) *out = v;
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               int* out) {
  std::int64_t v = 0;
  if (!ReadIntNode(n, s, c, d, &v)) return;
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    Fail(d, n, c, s, "integer " + n.scalar() + " does not fit in 32 bits");
    return;
  }
  const std::size_t before = d.size();
  CheckRange(static_cast<double>(v), n, s, c, d);
  if (d.size() == before) *out = static_cast<int>(v);
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               double* out) {
  double v = 0;
  if (!ReadNumberNode(n, s, c, d, &v)) return;
  const std::size_t before = d.size();
  CheckRange(v, n, s, c, d);
  if (d.size() == before) *out = v;
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::string* out) {
  ReadStringNode(n, s, c, d, out);
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::filesystem::path* out) {
  std::string text;
  if (!ReadStringNode(n, s, c, d, &text)) return;
  std::filesystem::path p(text);
  if (p.is_relative() && !text.empty()) {
    std::error_code ec;
    const std::filesystem::path source(n.location().file);
    if (!n.location().file.empty() && std::filesystem::is_regular_file(source, ec)) {
      p = source.parent_path() / p;
    }
    p = std::filesystem::absolute(p, ec).lexically_normal();
  }
  std::error_code ec;
  if (s.must_exist && !text.empty() && !std::filesystem::exists(p, ec)) {
    Fail(d, n, c, s, "'" + text + "' does not exist" + (p.string() == text ? "" : " (resolved to " + p.string() + ")"));
    return;
  }
  *out = p;
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<double>* out) {
  ReadList(n, s, c, d, out, [&](const ConfigNode& item, double* v) {
    if (!ReadNumberNode(item, s, c, d, v)) return false;
    const std::size_t before = d.size();
    CheckRange(*v, item, s, c, d);
    return d.size() == before;
  });
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<int>* out) {
  ReadList(n, s, c, d, out, [&](const ConfigNode& item, int* v) {
    const std::size_t before = d.size();
    ReadValue(item, s, c, d, v);
    return d.size() == before;
  });
}

void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<std::string>* out) {
  ReadList(n, s, c, d, out,
           [&](const ConfigNode& item, std::string* v) { return ReadStringNode(item, s, c, d, v); });
}

ConfigNode WriteValue(bool v) { return ConfigNode::Scalar(v ? "true" : "false"); }
ConfigNode WriteValue(int v) { return ConfigNode::Scalar(std::to_string(v)); }
ConfigNode WriteValue(std::int64_t v) { return ConfigNode::Scalar(std::to_string(v)); }
ConfigNode WriteValue(double v) {
  if (std::isinf(v)) return ConfigNode::Scalar(v > 0 ? ".inf" : "-.inf");
  std::string text = FormatNumber(v);
  // Keep a double looking like a double when written back ("1" would read as an int elsewhere).
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return ConfigNode::Scalar(text);
}
ConfigNode WriteValue(const std::string& v) { return ConfigNode::Scalar(v, {}, true); }
ConfigNode WriteValue(const std::filesystem::path& v) { return ConfigNode::Scalar(v.string(), {}, true); }

template <class V>
ConfigNode WriteListOf(const std::vector<V>& values) {
  ConfigNode seq = ConfigNode::Sequence();
  for (const V& v : values) seq.Append(WriteValue(v));
  return seq;
}
ConfigNode WriteValue(const std::vector<double>& v) { return WriteListOf(v); }
ConfigNode WriteValue(const std::vector<int>& v) { return WriteListOf(v); }
ConfigNode WriteValue(const std::vector<std::string>& v) { return WriteListOf(v); }

}  // namespace detail
}  // namespace mops
