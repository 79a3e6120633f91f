// proc3s: PRoC3S. The LLM writes gen_domain and gen_plan; the optimiser (uniform random sampling in
// the paper) samples the domain's box, passed to gen_plan by keyword; the best attempt's cost,
// terms, failures and picture are fed back for up to max_feedbacks more replies.
#include "mops/program_search.hpp"

namespace mops::methods {
namespace {

class Proc3s final : public ProgramSearchMethod {
 public:
  explicit Proc3s(const ProgramSearchOptions& o) : ProgramSearchMethod(o, "proc3s", ParameterSource::kDomain) {}
};

}  // namespace
}  // namespace mops::methods

MOPS_PLUGIN(mops::Method, "proc3s", "PRoC3S: samples the LLM program's parameter domain, with feedback",
            mops::methods::Proc3s, mops::ProgramSearchOptions)
