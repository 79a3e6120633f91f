// Typed, strictly parsed plugin options (Drake's typed YAML structs, Ceres' IsValid, pycma's
// "similar options"). A plugin declares its options once, as a struct with defaults and a static
// `Declare`; the same declaration gives the schema `mops describe` prints, the strict parser that
// rejects unknown keys, wrong types and out-of-range values with file:line:column, and the writer
// that records the resolved options (defaults included) in every run directory.
//
//   struct MyOptions {
//     double sigma0 = 0.1;
//     enum class Mode { kFast, kExact } mode = Mode::kFast;
//     static void Declare(mops::OptionsDeclaration<MyOptions>& d) {
//       d.Add("sigma0", &MyOptions::sigma0, "Initial step size.").Above(0);
//       d.Add("mode", &MyOptions::mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}},
//             "Speed/accuracy trade-off.");   // a choice, read into an enum
//     }
//   };
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "mops/config_node.hpp"
#include "mops/error.hpp"

namespace mops {

enum class OptionType { kBool, kInt, kDouble, kString, kPath, kDoubleList, kIntList, kStringList, kSection };

struct OptionsSchema;

/// What one option is: name, type, default, allowed values and a one-line description.
struct OptionSpec {
  std::string name;
  OptionType type = OptionType::kString;
  std::string description;
  bool required = false;
  bool nullable = false;  ///< null is allowed and means "unset"
  std::optional<double> minimum;
  std::optional<double> maximum;
  bool exclusive_minimum = false;
  bool exclusive_maximum = false;
  std::vector<std::string> choices;  ///< allowed strings (kString, kStringList); empty = any
  std::string default_text;          ///< flow YAML of the default; empty when required
  bool must_exist = false;           ///< kPath: the file or directory must exist
  std::shared_ptr<const OptionsSchema> section;  ///< the nested schema of a kSection

  /// "double", "int", "bool", "string", "list of double", "section", …
  std::string TypeText() const;
  /// "(0, inf)", "[1, 100]", "one of: a, b", or "" when unconstrained.
  std::string RangeText() const;
};

/// The ordered list of options of one plugin (or one section of the experiment).
struct OptionsSchema {
  std::vector<OptionSpec> fields;
  const OptionSpec* Find(std::string_view name) const;
  std::vector<std::string> Names() const;
};

/// Where options are read from, for messages.
struct OptionsContext {
  std::string path;      ///< dotted key path of the section, e.g. "optimizer.options"
  std::string owner;     ///< who owns the schema, e.g. "optimizer/cmaes"
  SourceLocation where;  ///< location of the section itself (used for missing keys)
};

/// Cross-field checks: an options struct may define `void Validate(mops::OptionChecks&) const`.
class OptionChecks {
 public:
  /// Records that `field` (a key of this section) has an invalid value, and why.
  void Fail(std::string field, std::string message) {
    failures_.emplace_back(std::move(field), std::move(message));
  }
  const std::vector<std::pair<std::string, std::string>>& failures() const { return failures_; }

 private:
  std::vector<std::pair<std::string, std::string>> failures_;
};

namespace detail {

using Diagnostics = std::vector<Diagnostic>;

struct FieldBinding {
  std::function<void(void*, const ConfigNode&, const OptionSpec&, const OptionsContext&,
                     Diagnostics&)>
      read;
  std::function<ConfigNode(const void*)> write;
};

struct BoundSchema {
  std::shared_ptr<OptionsSchema> schema = std::make_shared<OptionsSchema>();
  std::vector<FieldBinding> bindings;  // parallel to schema->fields
  std::function<void(const void*, OptionChecks&)> validate;
};

void ReadFields(const BoundSchema& bound, void* object, const ConfigNode* node,
                const OptionsContext& ctx, Diagnostics& out,
                const std::vector<std::string>& ignored_keys = {});
ConfigNode WriteFields(const BoundSchema& bound, const void* object);

// Scalar and list readers; each checks the type, range and choices of `spec`.
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               bool* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               int* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::int64_t* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               double* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::string* out);
/// A path given relative is taken relative to the directory of the file it is written in (a
/// preset, an experiment), or to the working directory when it comes from the command line.
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::filesystem::path* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<double>* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<int>* out);
void ReadValue(const ConfigNode& n, const OptionSpec& s, const OptionsContext& c, Diagnostics& d,
               std::vector<std::string>* out);

ConfigNode WriteValue(bool v);
ConfigNode WriteValue(int v);
ConfigNode WriteValue(std::int64_t v);
ConfigNode WriteValue(double v);
ConfigNode WriteValue(const std::string& v);
ConfigNode WriteValue(const std::filesystem::path& v);
ConfigNode WriteValue(const std::vector<double>& v);
ConfigNode WriteValue(const std::vector<int>& v);
ConfigNode WriteValue(const std::vector<std::string>& v);

template <class V>
struct TypeOf;
template <> struct TypeOf<bool> { static constexpr OptionType value = OptionType::kBool; };
template <> struct TypeOf<int> { static constexpr OptionType value = OptionType::kInt; };
template <> struct TypeOf<std::int64_t> { static constexpr OptionType value = OptionType::kInt; };
template <> struct TypeOf<double> { static constexpr OptionType value = OptionType::kDouble; };
template <> struct TypeOf<std::string> { static constexpr OptionType value = OptionType::kString; };
template <> struct TypeOf<std::filesystem::path> { static constexpr OptionType value = OptionType::kPath; };
template <> struct TypeOf<std::vector<double>> {
  static constexpr OptionType value = OptionType::kDoubleList;
};
template <> struct TypeOf<std::vector<int>> {
  static constexpr OptionType value = OptionType::kIntList;
};
template <> struct TypeOf<std::vector<std::string>> {
  static constexpr OptionType value = OptionType::kStringList;
};

template <class T>
concept Declarable = requires { &T::Declare; };

template <class T>
const BoundSchema& BoundSchemaOf();

}  // namespace detail

/// Passed to an options struct's static `Declare` to list its fields.
template <class T>
class OptionsDeclaration {
 public:
  /// Refines the spec of the field just added.
  class Field {
   public:
    explicit Field(OptionSpec* spec) : spec_(spec) {}
    /// The key must be given (its default is not used).
    Field& Required() {
      spec_->required = true;
      spec_->default_text.clear();
      return *this;
    }
    Field& AtLeast(double v) { return Min(v, false); }
    Field& Above(double v) { return Min(v, true); }
    Field& AtMost(double v) { return Max(v, false); }
    Field& Below(double v) { return Max(v, true); }
    Field& InRange(double lo, double hi) { return AtLeast(lo).AtMost(hi); }
    Field& OneOf(std::vector<std::string> choices) {
      spec_->choices = std::move(choices);
      return *this;
    }
    /// A path option whose file or directory must exist (checked when the config is validated).
    Field& MustExist() {
      spec_->must_exist = true;
      return *this;
    }

   private:
    Field& Min(double v, bool exclusive) {
      spec_->minimum = v;
      spec_->exclusive_minimum = exclusive;
      return *this;
    }
    Field& Max(double v, bool exclusive) {
      spec_->maximum = v;
      spec_->exclusive_maximum = exclusive;
      return *this;
    }
    OptionSpec* spec_;
  };

  explicit OptionsDeclaration(detail::BoundSchema* bound) : bound_(bound) {}

  /// Declares option `name` stored in `member`. Supported member types: bool, int, int64_t,
  /// double, std::string, std::filesystem::path, vectors of double/int/string, std::optional of a scalar type (null =
  /// unset), and a nested struct with its own `Declare` (a section).
  /// Declares a choice option stored as an enum: the schema lists the names, the parser accepts only
  /// them (suggesting the closest), the writer records the name.
  template <class E>
    requires std::is_enum_v<E>
  Field Add(std::string name, E T::*member, std::vector<std::pair<std::string, E>> names, std::string description) {
    OptionSpec spec;
    spec.name = std::move(name);
    spec.description = std::move(description);
    spec.type = OptionType::kString;
    for (const auto& [text, value] : names) spec.choices.push_back(text);
    auto table = std::make_shared<const std::vector<std::pair<std::string, E>>>(std::move(names));
    detail::FieldBinding binding;
    binding.read = [member, table](void* obj, const ConfigNode& node, const OptionSpec& spec, const OptionsContext& ctx,
                                   detail::Diagnostics& out) {
      std::string text;
      const std::size_t before = out.size();
      detail::ReadValue(node, spec, ctx, out, &text);
      if (out.size() != before) return;
      for (const auto& [n, v] : *table) {
        if (n == text) static_cast<T*>(obj)->*member = v;
      }
    };
    binding.write = [member, table](const void* obj) {
      const E v = static_cast<const T*>(obj)->*member;
      for (const auto& [n, value] : *table) {
        if (value == v) return detail::WriteValue(n);
      }
      return detail::WriteValue(std::string("?"));
    };
    bound_->schema->fields.push_back(std::move(spec));
    bound_->bindings.push_back(std::move(binding));
    return Field(&bound_->schema->fields.back());
  }

  template <class V>
    requires(!std::is_enum_v<V>)
  Field Add(std::string name, V T::*member, std::string description) {
    OptionSpec spec;
    spec.name = std::move(name);
    spec.description = std::move(description);
    detail::FieldBinding binding;
    if constexpr (detail::Declarable<V>) {
      spec.type = OptionType::kSection;
      spec.section = detail::BoundSchemaOf<V>().schema;
      binding.read = [member](void* obj, const ConfigNode& node, const OptionSpec& spec,
                              const OptionsContext& ctx, detail::Diagnostics& out) {
        OptionsContext child{ctx.path.empty() ? spec.name : ctx.path + "." + spec.name,
                             ctx.owner, node.location()};
        detail::ReadFields(detail::BoundSchemaOf<V>(), &(static_cast<T*>(obj)->*member), &node,
                           child, out);
      };
      binding.write = [member](const void* obj) {
        return detail::WriteFields(detail::BoundSchemaOf<V>(), &(static_cast<const T*>(obj)->*member));
      };
    } else if constexpr (IsOptional<V>::value) {
      using Inner = typename V::value_type;
      spec.type = detail::TypeOf<Inner>::value;
      spec.nullable = true;
      binding.read = [member](void* obj, const ConfigNode& node, const OptionSpec& spec,
                              const OptionsContext& ctx, detail::Diagnostics& out) {
        V& target = static_cast<T*>(obj)->*member;
        if (node.IsNull()) {
          target.reset();
          return;
        }
        Inner value{};
        const std::size_t before = out.size();
        detail::ReadValue(node, spec, ctx, out, &value);
        if (out.size() == before) target = value;
      };
      binding.write = [member](const void* obj) {
        const V& v = static_cast<const T*>(obj)->*member;
        return v ? detail::WriteValue(*v) : ConfigNode::Null();
      };
    } else {
      spec.type = detail::TypeOf<V>::value;
      binding.read = [member](void* obj, const ConfigNode& node, const OptionSpec& spec,
                              const OptionsContext& ctx, detail::Diagnostics& out) {
        detail::ReadValue(node, spec, ctx, out, &(static_cast<T*>(obj)->*member));
      };
      binding.write = [member](const void* obj) {
        return detail::WriteValue(static_cast<const T*>(obj)->*member);
      };
    }
    bound_->schema->fields.push_back(std::move(spec));
    bound_->bindings.push_back(std::move(binding));
    return Field(&bound_->schema->fields.back());
  }

 private:
  template <class X>
  struct IsOptional : std::false_type {};
  template <class X>
  struct IsOptional<std::optional<X>> : std::true_type {};

 private:
  detail::BoundSchema* bound_;
};

namespace detail {

template <class T>
const BoundSchema& BoundSchemaOf() {
  static const BoundSchema bound = [] {
    BoundSchema b;
    OptionsDeclaration<T> declaration(&b);
    T::Declare(declaration);
    const T defaults{};
    for (std::size_t i = 0; i < b.schema->fields.size(); ++i) {
      OptionSpec& spec = b.schema->fields[i];
      if (!spec.required && spec.type != OptionType::kSection) {
        const ConfigNode value = b.bindings[i].write(&defaults);
        spec.default_text = value.IsNull() ? std::string("null") : ToFlowYaml(value);
      }
    }
    if constexpr (requires(const T& t, OptionChecks& c) { t.Validate(c); }) {
      b.validate = [](const void* obj, OptionChecks& checks) {
        static_cast<const T*>(obj)->Validate(checks);
      };
    }
    return b;
  }();
  return bound;
}

}  // namespace detail

/// The schema of an options struct (what `mops describe` prints).
template <class T>
const OptionsSchema& SchemaOf() {
  return *detail::BoundSchemaOf<T>().schema;
}

/// Reads `node` (a map, or nullptr/null for "all defaults") into a T. Throws ConfigError listing
/// every unknown key (with the closest valid key), wrong type, out-of-range value and missing
/// required key, each with its file:line:column. `ignored_keys` are accepted and skipped.
template <class T>
T ParseOptions(const ConfigNode* node, const OptionsContext& ctx,
               const std::vector<std::string>& ignored_keys = {}) {
  T value{};
  detail::Diagnostics diagnostics;
  detail::ReadFields(detail::BoundSchemaOf<T>(), &value, node, ctx, diagnostics, ignored_keys);
  if (!diagnostics.empty()) throw ConfigError(std::move(diagnostics));
  return value;
}

/// The options as a map with every field (defaults included), for run records.
template <class T>
ConfigNode OptionsToNode(const T& value) {
  return detail::WriteFields(detail::BoundSchemaOf<T>(), &value);
}

/// For plugins without options.
struct NoOptions {
  static void Declare(OptionsDeclaration<NoOptions>&) {}
};

}  // namespace mops
