// Conformance suite of the solver plugins: the generic part for now; behavioural cases with known
// answers are added beside it as solver plugins arrive.
#include "mops/trajectory_solver.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(SolverConformance, TrajectorySolver);

}  // namespace
}  // namespace mops
