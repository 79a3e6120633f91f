#include "protocol.hpp"

#include <cmath>
#include <cstring>
#include <vector>

namespace mops::protocol {
namespace {

ProgramError Protocol(const std::string& what, const std::string& why) {
  return {ProgramErrorKind::kProtocol, what + ": " + why, 0};
}

ProgramErrorKind KindFromText(const std::string& kind) {
  static const std::pair<const char*, ProgramErrorKind> kinds[] = {
      {"syntax", ProgramErrorKind::kSyntax},
      {"exception", ProgramErrorKind::kException},
      {"missing_function", ProgramErrorKind::kMissingFunction},
      {"bad_return", ProgramErrorKind::kBadReturn},
      {"bad_arity", ProgramErrorKind::kBadArity},
      {"unknown_action", ProgramErrorKind::kUnknownAction},
      {"cpu_limit", ProgramErrorKind::kCpuLimit},
      {"memory_limit", ProgramErrorKind::kMemoryLimit},
      {"protocol", ProgramErrorKind::kProtocol},
  };
  for (const auto& [text, k] : kinds) {
    if (kind == text) return k;
  }
  return ProgramErrorKind::kProtocol;
}

// Checks a parameter tree without recursion: node types, depth, shapes; counts its numeric leaves.
bool CheckTree(const json& root, const ProgramLimits& limits, std::size_t* leaves, std::string* why) {
  struct Item {
    const json* node;
    int depth;
  };
  std::vector<Item> stack = {{&root, 1}};
  std::size_t nodes = 0;
  *leaves = 0;
  auto fail = [&](const std::string& w) {
    *why = w;
    return false;
  };
  const std::size_t max_leaves = static_cast<std::size_t>(std::max<std::int64_t>(0, limits.max_parameters));
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    if (depth > limits.max_depth) return fail("the parameter tree is nested deeper than " + std::to_string(limits.max_depth));
    if (++nodes > 4 * max_leaves + 10000) return fail("the parameter tree has too many nodes");
    if (!node->is_object() || !node->contains("t") || !(*node)["t"].is_string()) return fail("a tree node has no type");
    const std::string t = (*node)["t"].get<std::string>();
    if (t == "num") {
      ++*leaves;
    } else if (t == "fixed") {
      if (!node->contains("v")) return fail("a fixed node has no value");
    } else if (t == "array") {
      const json* shape = node->contains("shape") ? &(*node)["shape"] : nullptr;
      if (shape == nullptr || !shape->is_array() || shape->size() > 32) return fail("an array node has no valid shape");
      std::size_t count = 1;
      for (const json& d : *shape) {
        if (!d.is_number_unsigned() && !(d.is_number_integer() && d.get<std::int64_t>() >= 0)) {
          return fail("an array's shape holds a negative or non-integer size");
        }
        const std::uint64_t v = d.get<std::uint64_t>();
        if (v > max_leaves || (v > 0 && count > max_leaves / v)) return fail("an array has more than " + std::to_string(max_leaves) + " values");
        count *= static_cast<std::size_t>(v);
      }
      *leaves += count;
    } else if (t == "list" || t == "tuple" || t == "dict") {
      if (!node->contains("items") || !(*node)["items"].is_array()) return fail("a " + t + " node has no items");
      const json& items = (*node)["items"];
      if (t == "dict") {
        if (!node->contains("keys") || !(*node)["keys"].is_array() || (*node)["keys"].size() != items.size()) {
          return fail("a dict node's keys do not match its items");
        }
        for (const json& k : (*node)["keys"]) {
          if (!k.is_string()) return fail("a dict key is not a string");
        }
      }
      for (const json& item : items) stack.push_back({&item, depth + 1});
    } else if (t == "domain") {
      if (depth != 1 || !node->contains("entries") || !(*node)["entries"].is_array()) return fail("a domain has no entries");
      for (const json& e : (*node)["entries"]) {
        if (!e.is_object() || !e.contains("key") || !e["key"].is_string() || !e.contains("kind")) {
          return fail("a domain entry has no key or kind");
        }
        if (e["kind"] == "discrete") {
          if (!e.contains("values") || !e["values"].is_array() || e["values"].empty()) {
            return fail("a discrete domain entry has no values");
          }
          ++*leaves;
        } else if (e["kind"] == "continuous") {
          if (!e.contains("shape") || !e["shape"].is_array() || e["shape"].size() > 32) {
            return fail("a continuous domain entry has no valid shape");
          }
          std::size_t count = 1;
          for (const json& d : e["shape"]) {
            if (!(d.is_number_unsigned() || (d.is_number_integer() && d.get<std::int64_t>() >= 0))) {
              return fail("a domain entry's shape holds a negative or non-integer size");
            }
            const std::uint64_t v = d.get<std::uint64_t>();
            if (v > max_leaves || (v > 0 && count > max_leaves / v)) return fail("a domain entry has too many values");
            count *= static_cast<std::size_t>(v);
          }
          *leaves += count;
        } else {
          return fail("a domain entry's kind is neither discrete nor continuous");
        }
      }
    } else {
      return fail("unknown tree node type '" + Capped(t, 40) + "'");
    }
    if (*leaves > max_leaves) {
      return fail("more than " + std::to_string(max_leaves) + " parameters (run.program_max_parameters)");
    }
  }
  return true;
}

json Unflatten(const json& tree, const std::vector<double>& x, std::size_t& i) {
  const std::string t = tree.at("t");
  auto next = [&]() { return i < x.size() ? x[i++] : std::nan(""); };
  if (t == "num") return next();
  if (t == "fixed") return tree.at("v");
  if (t == "array") {
    std::size_t count = 1;
    for (const auto& d : tree.at("shape")) count *= d.get<std::size_t>();
    json flat = json::array();
    for (std::size_t k = 0; k < count; ++k) flat.push_back(next());
    return {{"shape", tree.at("shape")}, {"values", flat}};
  }
  if (t == "list" || t == "tuple") {
    json out = json::array();
    for (const auto& item : tree.at("items")) out.push_back(Unflatten(item, x, i));  // depth checked
    return out;
  }
  json out = json::object();
  const auto& keys = tree.at("keys");
  const auto& items = tree.at("items");
  for (std::size_t k = 0; k < keys.size(); ++k) out[keys[k].get<std::string>()] = Unflatten(items[k], x, i);
  return out;
}

class Reader {
 public:
  explicit Reader(const std::string& data) : data_(data) {}
  template <class T>
  bool Get(T* out) {
    if (data_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(out, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool Bytes(std::size_t n, std::string* out) {
    if (data_.size() - pos_ < n) return false;
    out->assign(data_, pos_, n);
    pos_ += n;
    return true;
  }
  bool Skip(std::size_t n) {
    if (data_.size() - pos_ < n) return false;
    pos_ += n;
    return true;
  }
  bool AtEnd() const { return pos_ == data_.size(); }

 private:
  const std::string& data_;
  std::size_t pos_ = 0;
};

}  // namespace

FrameReader::State FrameReader::Feed(const char* data, std::size_t size) {
  std::size_t used = 0;
  while (used < size && state_ == State::kNeedMore) {
    if (!have_length_) {
      const std::size_t take = std::min<std::size_t>(4 - header_.size(), size - used);
      header_.append(data + used, take);
      used += take;
      if (header_.size() == 4) {
        std::memcpy(&length_, header_.data(), 4);
        have_length_ = true;
        if (length_ > max_bytes_) return state_ = State::kTooLarge;
        body_.reserve(length_);
      }
    } else {
      const std::size_t take = std::min<std::size_t>(length_ - body_.size(), size - used);
      body_.append(data + used, take);
      used += take;
    }
    if (have_length_ && body_.size() == length_) state_ = State::kComplete;
  }
  if (state_ == State::kComplete && used < size) return state_ = State::kExtraBytes;
  return state_;
}

std::string Capped(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
  return std::string(text.substr(0, cut)) + "… [" + std::to_string(text.size() - cut) + " more bytes cut]";
}

ProgramError ParseReply(const std::string& body, const std::string& what, const ProgramLimits& limits, json* reply) {
  const int max_depth = limits.max_depth;
  try {
    *reply = json::parse(body, [max_depth](int depth, json::parse_event_t, json&) {
      if (depth > max_depth) throw std::runtime_error("nested deeper than " + std::to_string(max_depth));
      return true;
    });
  } catch (const std::exception& e) {
    *reply = json();
    return Protocol(what, "the worker's reply is not valid JSON (" + Capped(e.what(), 200) + ")");
  }
  if (!reply->is_object() || !reply->contains("ok") || !(*reply)["ok"].is_boolean()) {
    return Protocol(what, "the worker's reply has no status");
  }
  if (!(*reply)["ok"].get<bool>()) {
    ProgramError e;
    const json& kind = (*reply)["kind"];
    e.kind = KindFromText(kind.is_string() ? kind.get<std::string>() : "protocol");
    const json& message = reply->contains("message") ? (*reply)["message"] : json();
    e.message = Capped(message.is_string() ? message.get<std::string>() : what + " failed",
                       static_cast<std::size_t>(std::max<std::int64_t>(64, limits.max_message_bytes)));
    const json& line = reply->contains("line") ? (*reply)["line"] : json();
    e.line = line.is_number_integer() ? static_cast<int>(std::clamp<std::int64_t>(line.get<std::int64_t>(), 0, 1 << 30)) : 0;
    if (e.kind == ProgramErrorKind::kNone) e.kind = ProgramErrorKind::kProtocol;
    return e;
  }
  return {};
}

ProgramError ReadParameters(const json& reply, bool domain, const ProgramLimits& limits, const std::string& what,
                            ProgramParameters* p) {
  const std::size_t max = static_cast<std::size_t>(std::max<std::int64_t>(0, limits.max_parameters));
  auto numbers = [&](const char* key, std::vector<double>* out) -> std::string {
    if (!reply.contains(key) || !reply[key].is_array()) return std::string("no '") + key + "' list";
    if (reply[key].size() > max) {
      return std::to_string(reply[key].size()) + " parameters; at most " + std::to_string(max) +
             " are allowed (run.program_max_parameters)";
    }
    for (const json& v : reply[key]) {
      if (!v.is_number()) return std::string("'") + key + "' holds a non-number";
      const double d = v.get<double>();
      if (!std::isfinite(d)) return std::string("'") + key + "' holds a value that is not finite";
      out->push_back(d);
    }
    return {};
  };
  if (!reply.contains("names") || !reply["names"].is_array()) return Protocol(what, "the reply has no parameter names");
  if (reply["names"].size() > max) {
    return {ProgramErrorKind::kBadReturn,
            what + " returned " + std::to_string(reply["names"].size()) + " parameters; at most " + std::to_string(max) +
                " are allowed (run.program_max_parameters)",
            0};
  }
  std::vector<std::string> names;
  for (const json& n : reply["names"]) {
    if (!n.is_string()) return Protocol(what, "a parameter name is not a string");
    names.push_back(Capped(n.get<std::string>(), 200));
  }
  std::vector<double> x0, lower, upper;
  std::string why;
  if (domain) {
    why = numbers("lower", &lower);
    if (why.empty()) why = numbers("upper", &upper);
    if (why.empty() && (lower.size() != names.size() || upper.size() != names.size())) {
      why = "the box has " + std::to_string(lower.size()) + " lower and " + std::to_string(upper.size()) +
            " upper bounds for " + std::to_string(names.size()) + " names";
    }
    for (std::size_t k = 0; why.empty() && k < lower.size(); ++k) {
      if (lower[k] > upper[k]) why = "parameter " + names[k] + " has lower > upper";
    }
  } else {
    why = numbers("x0", &x0);
    if (why.empty() && x0.size() != names.size()) {
      why = "x0 has " + std::to_string(x0.size()) + " values for " + std::to_string(names.size()) + " names";
    }
  }
  if (!why.empty()) {
    return {why.find("at most") != std::string::npos ? ProgramErrorKind::kBadReturn : ProgramErrorKind::kProtocol,
            what + ": " + why, 0};
  }
  if (!reply.contains("tree")) return Protocol(what, "the reply has no parameter tree");
  std::size_t leaves = 0;
  if (!CheckTree(reply["tree"], limits, &leaves, &why)) return Protocol(what, why);
  if (domain != (reply["tree"]["t"] == "domain")) return Protocol(what, "the parameter tree is of the wrong kind");
  if (leaves != names.size()) {
    return Protocol(what, "the parameter tree has " + std::to_string(leaves) + " values for " +
                              std::to_string(names.size()) + " names");
  }
  p->names = std::move(names);
  p->lower = std::move(lower);
  p->upper = std::move(upper);
  if (domain) {
    for (std::size_t k = 0; k < p->lower.size(); ++k) p->x0.push_back(0.5 * (p->lower[k] + p->upper[k]));
  } else {
    p->x0 = std::move(x0);
  }
  p->tree_json = reply["tree"].dump(-1, ' ', false, json::error_handler_t::replace);
  return {};
}

bool DecodePlan(const std::string& raw, const ProgramLimits& limits, PlanResult* result, std::string* why) {
  Reader r(raw);
  char tag = 0;
  std::uint32_t count = 0;
  auto fail = [&](const std::string& w) {
    *why = w;
    result->actions.clear();
    return false;
  };
  if (!r.Get(&tag) || tag != 'A' || !r.Get(&count)) return fail("the worker's plan reply is malformed");
  if (count > static_cast<std::uint64_t>(std::max<std::int64_t>(0, limits.max_actions))) {
    return fail("the plan has " + std::to_string(count) + " actions; at most " + std::to_string(limits.max_actions) +
                " are allowed (run.program_max_actions)");
  }
  // Each action needs at least 5 bytes: a count that the bytes cannot hold is a lie.
  if (count > raw.size() / 5) return fail("the worker's plan reply is malformed");
  result->actions.reserve(count);
  for (std::uint32_t a = 0; a < count; ++a) {
    std::uint16_t name_length = 0, params = 0;
    Action action;
    char kind = 0;
    if (!r.Get(&name_length) || !r.Get(&params) || !r.Bytes(name_length, &action.name) || !r.Get(&kind)) {
      return fail("the worker's plan reply is malformed");
    }
    if (params > 64) return fail("action " + std::to_string(a) + " has " + std::to_string(params) + " parameters; at most 64");
    if (kind != 'F' && kind != 'M') return fail("the worker's plan reply is malformed");
    action.params.reserve(params);
    for (std::uint16_t p = 0; p < params; ++p) {
      char t = 'f';
      if (kind == 'M' && !r.Get(&t)) return fail("the worker's plan reply is malformed");
      if (t == 'f') {
        double v = 0;
        if (!r.Get(&v)) return fail("the worker's plan reply is malformed");
        action.params.emplace_back(v);
      } else if (t == 'n') {
        action.params.emplace_back(std::monostate{});
      } else if (t == 'b') {
        std::uint8_t b = 0;
        if (!r.Get(&b)) return fail("the worker's plan reply is malformed");
        action.params.emplace_back(b != 0);
      } else if (t == 's') {
        std::uint32_t n = 0;
        std::string text;
        if (!r.Get(&n) || n > 4096 || !r.Bytes(n, &text)) return fail("the worker's plan reply is malformed");
        action.params.emplace_back(std::move(text));
      } else {
        return fail("the worker's plan reply is malformed");
      }
    }
    result->actions.push_back(std::move(action));
  }
  std::uint32_t output_length = 0;
  std::uint8_t truncated = 0;
  std::string output;
  if (!r.Get(&output_length) || !r.Get(&truncated) || !r.Bytes(output_length, &output) || !r.AtEnd()) {
    return fail("the worker's plan reply is malformed");
  }
  const std::size_t cap = static_cast<std::size_t>(std::max<std::int64_t>(0, limits.output_bytes));
  result->output_truncated = truncated != 0 || output.size() > cap;
  result->output = output.size() > cap ? Capped(output, cap) : std::move(output);
  return true;
}

std::string ParamsToJson(const json& tree, const std::vector<double>& x) {
  if (tree.is_null()) return "null";
  if (tree.value("t", "") == "domain") {
    json out = json::object();
    std::size_t i = 0;
    for (const json& e : tree.at("entries")) {
      const std::string key = e.at("key");
      if (e.at("kind") == "discrete") {
        const auto& values = e.at("values");
        const double v = i < x.size() ? x[i++] : 0;
        const double clamped = std::isfinite(v) ? std::clamp(std::floor(v), 0.0, static_cast<double>(values.size() - 1)) : 0;
        out[key] = values[static_cast<std::size_t>(clamped)];
      } else {
        std::size_t count = 1;
        for (const auto& d : e.at("shape")) count *= d.get<std::size_t>();
        if (e.at("shape").empty()) {
          out[key] = i < x.size() ? x[i++] : 0;
        } else {
          json values = json::array();
          for (std::size_t k = 0; k < count && i < x.size(); ++k) values.push_back(x[i++]);
          out[key] = {{"shape", e.at("shape")}, {"values", values}};
        }
      }
    }
    return out.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  std::size_t i = 0;
  return Unflatten(tree, x, i).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace mops::protocol
