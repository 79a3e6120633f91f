// cap: Code-as-Policies. One LLM reply; its gen_plan(state) is executed as written, once. No
// parameters, no optimisation, no feedback (the reference ignores max_feedbacks for CaP).
#include "mops/program_search.hpp"

namespace mops::methods {
namespace {

struct CapOptions {
  std::optional<double> target;
  static void Declare(OptionsDeclaration<CapOptions>& d) {
    d.Add("target", &CapOptions::target, "Success threshold (null: the task's own target).");
  }
};

class Cap final : public Method {
 public:
  explicit Cap(const CapOptions& o) : o_(o) {}
  std::vector<PluginKind> Needs() const override { return ProgramSearchNeeds(ParameterSource::kNone); }

 protected:
  void DoRun(MethodContext& context, MethodResult* result) override {
    ProgramSearchSettings s;
    s.prompt_style = "cap";
    s.parameters = ParameterSource::kNone;
    s.attempts = 1;
    s.budget = 1;
    s.target = o_.target;
    *result = RunProgramSearch(context, s);
  }

 private:
  CapOptions o_;
};

}  // namespace
}  // namespace mops::methods

MOPS_PLUGIN(mops::Method, "cap", "Code-as-Policies: the LLM program's plan as written, one evaluation",
            mops::methods::Cap, mops::methods::CapOptions)
