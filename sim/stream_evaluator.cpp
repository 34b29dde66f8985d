// The stream evaluator: evaluations kept in flight one by one over any EvaluationBackend, for
// the asynchronous steady state (sim/evaluation.hpp). A backend runs one batch at a time and a
// batch cannot grow, so the jobs submitted while a batch runs wait for it to end and then start
// together as the next one; each record is seen as its own job finishes
// (EvaluationBackend::finished), so the caller breeds and submits the next child at once.
#include <algorithm>
#include <chrono>
#include <utility>

#include "sim/sim.hpp"

namespace evo::sim {

StreamEvaluator::StreamEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend)
    : task_(std::move(task)), backend_(std::move(backend)) {
  if (!backend_) throw evo::UsageError("StreamEvaluator: no backend");
  check_batch(task_, {});
}

StreamEvaluator::~StreamEvaluator() { cancel(); }

void StreamEvaluator::submit(uint64_t id, evo::Controller controller) {
  auto same = [&](const auto& e) { return e.first == id; };
  if (std::any_of(queued_.begin(), queued_.end(), same) || std::any_of(done_.begin(), done_.end(), same) ||
      (running_ && std::find(batch_ids_.begin(), batch_ids_.end(), id) != batch_ids_.end()))
    throw evo::UsageError("StreamEvaluator::submit: job " + std::to_string(id) + " is already in flight");
  auto c = std::make_unique<evo::Controller>(std::move(controller));
  const evo::Controller* p = c.get();
  check_batch(task_, std::span<const evo::Controller* const>(&p, 1));
  queued_.emplace_back(id, std::move(c));
  ++in_flight_;
  if (!running_) start_batch();
}

void StreamEvaluator::start_batch() {
  if (running_ || queued_.empty()) return;
  batch_ids_.clear();
  batch_controllers_.clear();
  batch_jobs_.clear();
  for (auto& [id, c] : queued_) {
    batch_ids_.push_back(id);
    batch_jobs_.push_back(c.get());
    batch_controllers_.push_back(std::move(c));
  }
  queued_.clear();
  batch_out_.assign(batch_jobs_.size(), RunRecord{});
  seen_.assign(batch_jobs_.size(), 0);
  backend_->start(task_, batch_jobs_, batch_out_.data());
  running_ = true;
  simulated_ += batch_jobs_.size();
}

void StreamEvaluator::collect(bool all) {
  for (size_t i = 0; i < batch_jobs_.size(); ++i)
    if (!seen_[i] && (all || backend_->finished(i))) {
      seen_[i] = 1;
      done_.emplace_back(batch_ids_[i], std::move(batch_out_[i]));
      fresh_.push_back(batch_ids_[i]);
    }
}

std::vector<uint64_t> StreamEvaluator::wait(long timeout_ms) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::milliseconds(std::max(0L, timeout_ms));
  for (;;) {
    if (!running_) start_batch();
    if (!running_) break;
    const long left = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count());
    size_t n = 0;
    try {
      // Short slices: the backend's wait returns early only when the whole batch is done.
      n = backend_->wait(std::clamp(left, 0L, 2L));
    } catch (...) {
      running_ = false;  // the backend closed the batch before rethrowing a job's error
      throw;
    }
    if (n >= batch_jobs_.size()) {
      collect(true);
      running_ = false;
      start_batch();  // keep the slots busy: what was queued meanwhile starts now
    } else {
      collect(false);
    }
    if (!fresh_.empty() || Clock::now() >= deadline) break;
  }
  std::vector<uint64_t> out = std::move(fresh_);
  fresh_.clear();
  return out;
}

RunRecord StreamEvaluator::take(uint64_t id) {
  auto it = std::find_if(done_.begin(), done_.end(), [&](const auto& e) { return e.first == id; });
  if (it == done_.end()) throw evo::UsageError("StreamEvaluator::take: job " + std::to_string(id) + " has not finished");
  RunRecord r = std::move(it->second);
  done_.erase(it);
  --in_flight_;
  return r;
}

void StreamEvaluator::cancel() {
  if (running_) backend_->cancel();
  running_ = false;
  queued_.clear();
  done_.clear();
  fresh_.clear();
  in_flight_ = 0;
}

}  // namespace evo::sim
