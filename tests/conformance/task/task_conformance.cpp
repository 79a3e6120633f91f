// Conformance suite of the task plugins: the generic checks plus the task ones (a loaded
// environment, goal text, a finite success target, an empty rollout that is not a success).
#include "mops/task.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(TaskConformance, Task);
MOPS_DETAIL_CONFORMANCE_CASE(TaskConformance, Task, NamesItsEnvironment, "task_environment")
MOPS_DETAIL_CONFORMANCE_CASE(TaskConformance, Task, Behaviour, "task_behaviour")

}  // namespace
}  // namespace mops
