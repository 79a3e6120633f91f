// mops: the paper's method. The LLM writes gen_initial_guess and gen_plan; the optimiser tunes the
// flattened initial guess (passed to gen_plan positionally, as the reference does); the best
// attempt's cost, terms, failures and picture are fed back for up to max_feedbacks more replies.
#include "mops/program_search.hpp"

namespace mops::methods {
namespace {

class Mops final : public ProgramSearchMethod {
 public:
  explicit Mops(const ProgramSearchOptions& o) : ProgramSearchMethod(o, "mops", ParameterSource::kInitialGuess) {}
};

}  // namespace
}  // namespace mops::methods

MOPS_PLUGIN(mops::Method, "mops", "MOPS: the optimiser tunes the LLM program's constraint parameters, with feedback",
            mops::methods::Mops, mops::ProgramSearchOptions)
