// The population evaluator: the evaluation policy every driver shares (the Guile glue, C++
// drivers, benchmarks), over any EvaluationBackend. Equal controllers are simulated once per
// call and the previous call's records are reused; identity is by hash, verified by equality,
// so a hash collision can never give an individual another's record.
#include <algorithm>
#include <unordered_map>
#include <utility>

#include "sim/sim.hpp"

namespace evo::sim {

PopulationEvaluator::PopulationEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend)
    : task_(std::move(task)), backend_(std::move(backend)) {
  if (!backend_) throw evo::UsageError("PopulationEvaluator: no backend");
  check_batch(task_, {});
}

PopulationEvaluator::~PopulationEvaluator() { cancel(); }

void PopulationEvaluator::begin(std::span<const evo::Controller* const> population) {
  if (active_) throw evo::UsageError("PopulationEvaluator::begin: a call is in progress");
  const size_t n = population.size();
  for (size_t i = 0; i < n; ++i)
    if (!population[i]) throw evo::UsageError("evaluate: job " + std::to_string(i) + " has no controller");
  // The cache first: a controller found there was checked against this task (the evaluator's
  // task never changes) when it entered it, so only the others are checked (check_batch's
  // rule and message, in index order, before any state changes). Checking every controller
  // of every generation again was a tenth of this call's serial time.
  std::vector<long> cached(n, -1);
  std::vector<uint64_t> hashes(n);
  auto by_hash = [](const std::pair<uint64_t, Entry>& e, uint64_t h) { return e.first < h; };
  for (size_t i = 0; i < n; ++i) {
    const evo::Controller& c = *population[i];
    const uint64_t h = hashes[i] = hash(c);
    for (auto it = std::lower_bound(cache_.begin(), cache_.end(), h, by_hash); it != cache_.end() && it->first == h;
         ++it)
      if (it->second.controller == c) {
        cached[i] = it - cache_.begin();
        break;
      }
  }
  {
    const ControllerChecker checker(task_.creature);
    for (size_t i = 0; i < n; ++i) {
      if (cached[i] >= 0 || (i > 0 && population[i] == population[i - 1])) continue;
      try {
        checker.check(*population[i]);
      } catch (const evo::UsageError& e) {
        throw evo::UsageError("evaluate: controller " + std::to_string(i) + ": " + e.what());
      }
    }
  }
  population_.assign(population.begin(), population.end());
  hashes_ = std::move(hashes);
  cached_ = std::move(cached);
  job_of_.assign(n, -1);
  jobs_.clear();
  std::unordered_multimap<uint64_t, size_t> pending;  // hash -> job index
  for (size_t i = 0; i < n; ++i) {
    const evo::Controller& c = *population_[i];
    const uint64_t h = hashes_[i];
    if (cached_[i] >= 0) {
      ++stats_.cache_hits;
      continue;
    }
    auto [lo, hi] = pending.equal_range(h);
    for (auto it = lo; it != hi && job_of_[i] < 0; ++it)
      if (*jobs_[it->second] == c) job_of_[i] = static_cast<long>(it->second);
    if (job_of_[i] >= 0) {
      ++stats_.duplicate_hits;
      continue;
    }
    job_of_[i] = static_cast<long>(jobs_.size());
    pending.emplace(h, jobs_.size());
    jobs_.push_back(&c);
  }
  stats_.evaluated += n;
  records_.assign(jobs_.size(), RunRecord{});
  ready_ = 0;
  active_ = true;
  if (!jobs_.empty()) {
    try {
      backend_->start(task_, jobs_, records_.data());
      started_ = std::chrono::steady_clock::now();
      running_ = true;
    } catch (...) {
      active_ = false;
      throw;
    }
  }
}

size_t PopulationEvaluator::wait(long timeout_ms) {
  if (!active_) throw evo::UsageError("PopulationEvaluator::wait: no call in progress");
  if (jobs_.empty()) return 0;
  try {
    const size_t done = backend_->wait(timeout_ms);
    if (done >= jobs_.size()) {
      ready_ = population_.size();  // for backends that do not track ready()
      stop_clock();
    }
    return done;
  } catch (...) {
    stop_clock();
    active_ = false;  // the backend's batch is over; the cache stays the previous call's
    throw;
  }
}

size_t PopulationEvaluator::ready() {
  if (!active_) throw evo::UsageError("PopulationEvaluator::ready: no call in progress");
  const size_t n = population_.size();
  if (ready_ == n) return n;
  // Jobs are numbered in order of first appearance, so an individual's job is known once the
  // backend's ready prefix passes it; an equal individual's job is an earlier one.
  const size_t jobs_ready = jobs_.empty() ? 0 : backend_->ready();
  while (ready_ < n && (cached_[ready_] >= 0 || static_cast<size_t>(job_of_[ready_]) < jobs_ready)) ++ready_;
  return ready_;
}

std::vector<size_t> PopulationEvaluator::job_individuals() const {
  if (!active_) throw evo::UsageError("PopulationEvaluator::job_individuals: no call in progress");
  // Jobs are numbered in order of first appearance: job j's individual is the first with it.
  std::vector<size_t> out;
  out.reserve(jobs_.size());
  for (size_t i = 0; i < population_.size(); ++i)
    if (cached_[i] < 0 && job_of_[i] == static_cast<long>(out.size())) out.push_back(i);
  return out;
}

const RunRecord& PopulationEvaluator::record(size_t i) const {
  if (!active_ || i >= ready_) throw evo::UsageError("PopulationEvaluator::record: individual " + std::to_string(i) + " is not ready");
  return cached_[i] >= 0 ? cache_[static_cast<size_t>(cached_[i])].second.record : records_[static_cast<size_t>(job_of_[i])];
}

void PopulationEvaluator::stop_clock() {
  if (!running_) return;
  running_ = false;
  stats_.running_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void PopulationEvaluator::cancel() {
  if (!active_) return;
  stop_clock();
  backend_->cancel();
  active_ = false;
}

std::vector<RunRecord> PopulationEvaluator::finish() {
  if (!active_) throw evo::UsageError("PopulationEvaluator::finish: no call in progress");
  active_ = false;
  const size_t n = population_.size();
  stats_.simulated += jobs_.size();
  std::vector<RunRecord> out(n);
  for (size_t i = 0; i < n; ++i)
    out[i] = cached_[i] >= 0 ? cache_[static_cast<size_t>(cached_[i])].second.record
                             : records_[static_cast<size_t>(job_of_[i])];
  // The new cache: exactly this call's distinct controllers, sorted by hash (stable, so equal
  // hashes keep population order and the first of equal controllers is the one kept).
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return hashes_[a] < hashes_[b]; });
  std::vector<std::pair<uint64_t, Entry>> next;
  next.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = order[k];
    const evo::Controller& c = *population_[i];
    bool present = false;
    for (size_t j = next.size(); j-- > 0 && next[j].first == hashes_[i] && !present;)
      present = next[j].second.controller == c;
    if (present) continue;
    // A controller found in the old cache moves from there (the old cache is dropped below):
    // only new controllers are copied, so a generation of elites and clones copies little.
    if (cached_[i] >= 0)
      next.push_back({hashes_[i], Entry{std::move(cache_[static_cast<size_t>(cached_[i])].second.controller), out[i]}});
    else
      next.push_back({hashes_[i], Entry{c, out[i]}});
  }
  cache_ = std::move(next);
  stats_.cached = cache_.size();
  population_.clear();
  jobs_.clear();
  records_.clear();
  return out;
}

std::vector<RunRecord> PopulationEvaluator::evaluate(std::span<const evo::Controller* const> population) {
  begin(population);
  while (wait(1000) < jobs()) {
  }
  return finish();
}

std::vector<RunRecord> PopulationEvaluator::evaluate(std::span<const evo::Controller> population) {
  std::vector<const evo::Controller*> ptrs;
  ptrs.reserve(population.size());
  for (const evo::Controller& c : population) ptrs.push_back(&c);
  return evaluate(std::span<const evo::Controller* const>(ptrs));
}

EvaluationStats PopulationEvaluator::stats() const { return stats_; }

}  // namespace evo::sim
