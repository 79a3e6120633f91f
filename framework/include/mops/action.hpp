// An action of an LLM program's plan: Action("draw_line", [x0, y0, x1, y1]).
#pragma once

#include <cstddef>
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

/// Reads an action whose parameters are numbers named `names` into `values` (one per name). On a
/// wrong count or a parameter that is not a number, returns false with `error` naming the action
/// (index `index` and name) and the parameter, as environments report them:
/// "action 1 ('draw_line') needs 4 numbers [x0, y0, x1, y1], got 3", "action 0 ('draw_line'): y0 is
/// not a number".
bool ReadNumbers(const Action& action, std::size_t index, const char* const* names, std::size_t count, double* values,
                 std::string* error);
template <std::size_t N>
bool ReadNumbers(const Action& action, std::size_t index, const char* const (&names)[N], double (&values)[N],
                 std::string* error) {
  return ReadNumbers(action, index, names, N, values, error);
}

}  // namespace mops
