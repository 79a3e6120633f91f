// Conformance suite of the environment plugins: the generic part for now; behavioural cases with known
// answers are added beside it as environment plugins arrive.
#include "mops/environment.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(EnvironmentConformance, Environment);

}  // namespace
}  // namespace mops
