// An out-of-tree method plugin: best-of-n programs without optimisation. The LLM is asked n times
// for a Code-as-Policies program, each time from the first prompt (independent samples, no
// feedback); every program's plan is evaluated once, as written; the best one is the result. A new
// baseline is this one .cpp built against the installed mops — the host is not rebuilt.
#include <mops/program_search.hpp>  // RunProgramSearch: the framework's attempt loop

namespace best_of_n {
namespace {

struct Options {
  int n = 3;
  std::optional<double> target;
  static void Declare(mops::OptionsDeclaration<Options>& d) {
    d.Add("n", &Options::n, "Programs to ask the LLM for (independent samples of the first prompt).").InRange(1, 100);
    d.Add("target", &Options::target, "Stop early once a program reaches this cost (null: the task's target).");
  }
};

class BestOfN final : public mops::Method {
 public:
  explicit BestOfN(const Options& options) : options_(options) {}
  // What validation must find in the experiment: everything CaP needs (no optimiser).
  std::vector<mops::PluginKind> Needs() const override {
    return mops::ProgramSearchNeeds(mops::ParameterSource::kNone);
  }

 protected:
  void DoRun(mops::MethodContext& context, mops::MethodResult* result) override {
    mops::ProgramSearchSettings s;
    s.prompt_style = "cap";  // the environment's Code-as-Policies prompts
    s.parameters = mops::ParameterSource::kNone;
    s.attempts = options_.n;
    s.feedback = false;
    s.target = options_.target;
    *result = mops::RunProgramSearch(context, s);
  }

 private:
  Options options_;
};

}  // namespace
}  // namespace best_of_n

MOPS_PLUGIN(mops::Method, "best_of_n", "Best of n LLM programs, each evaluated once (an out-of-tree example)",
            best_of_n::BestOfN, best_of_n::Options)
