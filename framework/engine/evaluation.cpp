#include "mops/evaluation.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>

#include <sched.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <latch>
#include <thread>

namespace mops {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Evaluation EvaluateOne(const std::vector<double>& x, std::int64_t index, const EvaluationFunction& evaluate,
                       double penalty) {
  Evaluation r;
  const auto start = Clock::now();
  try {
    r = evaluate(x, index);
    if (std::isnan(r.value) && r.ok) {
      r.ok = false;
      r.error = "the objective returned NaN";
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
  } catch (...) {
    r.ok = false;
    r.error = "the objective threw a non-standard exception";
  }
  r.index = index;
  r.x = x;
  if (!r.ok) r.value = penalty;
  r.seconds = Since(start);
  return r;
}

// Threads when the config says 0: the CPUs Slurm gave this task, else the CPUs this process may
// run on (affinity, which containers and `taskset` narrow), else the machine's.
int DefaultWorkers() {
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
    const int n = std::atoi(slurm);
    if (n > 0) return n;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

EvaluationFunction FromObjective(ObjectiveFunction objective) {
  return [objective = std::move(objective)](const std::vector<double>& x, std::int64_t index) {
    Evaluation e;
    e.value = objective(x, index);
    return e;
  };
}

struct ParallelEvaluator::Pool {
  explicit Pool(int n) : pool(static_cast<std::size_t>(n)) {}
  ~Pool() { pool.join(); }
  boost::asio::thread_pool pool;
};

ParallelEvaluator::ParallelEvaluator(int workers)
    : workers_(workers > 0 ? workers : DefaultWorkers()) {
  if (workers_ > 1) pool_ = std::make_unique<Pool>(workers_);
}

ParallelEvaluator::~ParallelEvaluator() = default;

std::vector<Evaluation> ParallelEvaluator::Evaluate(const std::vector<std::vector<double>>& xs,
                                                    std::int64_t first_index, const EvaluationFunction& objective,
                                                    double penalty) {
  std::vector<Evaluation> records(xs.size());
  if (!pool_ || xs.size() <= 1) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      records[i] = EvaluateOne(xs[i], first_index + static_cast<std::int64_t>(i), objective, penalty);
    }
    return records;
  }
  std::latch done(static_cast<std::ptrdiff_t>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) {
    boost::asio::post(pool_->pool, [&, i] {
      records[i] = EvaluateOne(xs[i], first_index + static_cast<std::int64_t>(i), objective, penalty);
      done.count_down();
    });
  }
  done.wait();
  return records;
}

MinimizeResult Minimize(Optimizer& optimizer, const OptimizerProblem& problem, Rng rng, const ObjectiveFunction& objective,
                        ParallelEvaluator& evaluator, double penalty, const BatchCallback& on_batch,
                        const StopCondition& stop) {
  return Minimize(optimizer, problem, rng, FromObjective(objective), evaluator, penalty, on_batch, stop);
}

MinimizeResult Minimize(Optimizer& optimizer, const OptimizerProblem& problem, Rng rng, const EvaluationFunction& objective,
                        ParallelEvaluator& evaluator, double penalty, const BatchCallback& on_batch,
                        const StopCondition& stop, const BatchStop& until) {
  MinimizeResult result;
  const auto start = Clock::now();
  auto t = Clock::now();
  optimizer.Initialize(problem, rng);
  result.optimizer_seconds += Since(t);
  std::vector<double> values;
  while (true) {
    t = Clock::now();
    const std::vector<std::vector<double>> xs = optimizer.Ask();
    result.optimizer_seconds += Since(t);
    if (xs.empty()) break;
    std::vector<Evaluation> records = evaluator.Evaluate(xs, optimizer.evaluations(), objective, penalty);
    values.resize(records.size());
    for (std::size_t i = 0; i < records.size(); ++i) {
      values[i] = records[i].value;
      result.failures += records[i].ok ? 0 : 1;
      // The optimiser's rule for its best point: the first strictly lower value, NaN and ±inf as +inf.
      const double v = std::isfinite(values[i]) ? values[i] : INFINITY;
      if (!result.has_best || v < result.best_evaluation.value) {
        result.best_evaluation = records[i];
        result.best_evaluation.value = v;
        result.has_best = true;
      }
    }
    t = Clock::now();
    optimizer.Tell(values);
    result.optimizer_seconds += Since(t);
    if (on_batch) on_batch(records, optimizer);
    // A stop first: evaluations it cut short come back as the penalty, and a batch of equal
    // penalties can make the optimiser report flat fitness, which is not why the run ended.
    if (stop.StopRequested()) {
      result.stop_reasons.push_back(StopReason{"stopped", stop.Cancelled() ? "the run was stopped" : "the run's time limit"});
      break;
    }
    if (optimizer.Stopped()) break;
    if (until) {
      if (std::optional<StopReason> reason = until()) {
        result.stop_reasons.push_back(std::move(*reason));
        break;
      }
    }
  }
  result.best = optimizer.best();
  result.stop_reasons.insert(result.stop_reasons.begin(), optimizer.stop_reasons().begin(),
                             optimizer.stop_reasons().end());
  result.evaluations = optimizer.evaluations();
  result.wall_seconds = Since(start);
  return result;
}

}  // namespace mops
