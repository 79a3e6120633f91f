// An action of an LLM program's plan: Action("draw_line", [x0, y0, x1, y1]).
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace mops {

/// One parameter of an action: None, a bool, a number or a string (frame names, pick axes).
using ActionParam = std::variant<std::monostate, bool, double, std::string>;

struct Action {
  std::string name;
  std::vector<ActionParam> params;
};

}  // namespace mops
