// Conformance suite of the task plugins: the generic part for now; behavioural cases with known
// answers are added beside it as task plugins arrive.
#include "mops/task.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(TaskConformance, Task);

}  // namespace
}  // namespace mops
