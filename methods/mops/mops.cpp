// mops: the paper's method. The LLM writes gen_initial_guess and gen_plan; the optimiser tunes the
// flattened initial guess (passed to gen_plan positionally, as the reference does); the best
// attempt's cost, terms, failures and picture are fed back for up to max_feedbacks more replies.
#include "mops/program_search.hpp"

namespace mops::methods {
namespace {

class Mops final : public Method {
 public:
  explicit Mops(const ProgramSearchOptions& o) : o_(o) {}
  std::vector<PluginKind> Needs() const override { return ProgramSearchNeeds(ParameterSource::kInitialGuess); }

 protected:
  void DoRun(MethodContext& context, MethodResult* result) override {
    *result = RunProgramSearch(context, o_.Settings("mops", ParameterSource::kInitialGuess));
  }

 private:
  ProgramSearchOptions o_;
};

}  // namespace
}  // namespace mops::methods

MOPS_PLUGIN(mops::Method, "mops", "MOPS: the optimiser tunes the LLM program's constraint parameters, with feedback",
            mops::methods::Mops, mops::ProgramSearchOptions)
