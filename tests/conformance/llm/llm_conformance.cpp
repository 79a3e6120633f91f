// Conformance suite of the llm plugins: the generic part for now; behavioural cases with known
// answers are added beside it as llm plugins arrive.
#include "mops/llm_backend.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(LlmConformance, LlmBackend);

}  // namespace
}  // namespace mops
