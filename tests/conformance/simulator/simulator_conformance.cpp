// Conformance suite of the simulator plugins: the generic part for now; behavioural cases with known
// answers are added beside it as simulator plugins arrive.
#include "mops/simulator.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(SimulatorConformance, Simulator);

}  // namespace
}  // namespace mops
