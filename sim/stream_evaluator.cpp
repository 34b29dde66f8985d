// The stream evaluator: evaluations kept in flight one by one over any EvaluationBackend, for
// the asynchronous steady state (sim/evaluation.hpp). A backend runs one batch at a time and a
// batch cannot grow, so the jobs submitted while a batch runs wait for it to end and then start
// together as the next one; each record is seen as its own job finishes
// (EvaluationBackend::finished), so the caller breeds and submits the next child at once. With
// a capacity and a backend that has open batches (the thread and MPI backends), every job joins
// one open batch and starts as soon as a slot is free.
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "sim/sim.hpp"

namespace evo::sim {

StreamEvaluator::StreamEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend, size_t capacity)
    : task_(std::move(task)), backend_(std::move(backend)), capacity_(capacity) {
  if (!backend_) throw evo::UsageError("StreamEvaluator: no backend");
  check_batch(task_, {});
  if (capacity_ > 0) {
    open_jobs_.assign(capacity_, nullptr);
    open_out_.resize(capacity_);
    open_ids_.assign(capacity_, 0);
    open_controllers_.resize(capacity_);
    open_ = backend_->start_open(task_, open_jobs_.data(), open_out_.data(), 0, capacity_);
  }
}

StreamEvaluator::~StreamEvaluator() { cancel(); }

void StreamEvaluator::submit(uint64_t id, evo::Controller controller) {
  auto same = [&](const auto& e) { return e.first == id; };
  if (std::any_of(queued_.begin(), queued_.end(), same) || std::any_of(done_.begin(), done_.end(), same) ||
      (running_ && std::find(batch_ids_.begin(), batch_ids_.end(), id) != batch_ids_.end()))
    throw evo::UsageError("StreamEvaluator::submit: job " + std::to_string(id) + " is already in flight");
  if (open_ && std::any_of(open_pending_.begin(), open_pending_.end(), [&](size_t i) { return open_ids_[i] == id; }))
    throw evo::UsageError("StreamEvaluator::submit: job " + std::to_string(id) + " is already in flight");
  auto c = std::make_unique<evo::Controller>(std::move(controller));
  const evo::Controller* p = c.get();
  check_batch(task_, std::span<const evo::Controller* const>(&p, 1));
  if (open_) {
    if (count_ >= capacity_)
      throw evo::UsageError("StreamEvaluator::submit: the stream's capacity of " + std::to_string(capacity_) +
                            " jobs is used up");
    open_ids_[count_] = id;
    open_jobs_[count_] = p;
    open_controllers_[count_] = std::move(c);
    open_pending_.push_back(count_);
    ++count_;
    ++in_flight_;
    ++simulated_;
    backend_->extend(count_);
    return;
  }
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

void StreamEvaluator::collect_open() {
  for (size_t k = 0; k < open_pending_.size();) {
    const size_t i = open_pending_[k];
    if (backend_->failed(i)) throw std::runtime_error("evaluate: job " + std::to_string(open_ids_[i]) + " failed");
    if (backend_->finished(i)) {
      done_.emplace_back(open_ids_[i], std::move(open_out_[i]));
      fresh_.push_back(open_ids_[i]);
      open_controllers_[i].reset();
      open_pending_.erase(open_pending_.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
}

std::vector<uint64_t> StreamEvaluator::wait(long timeout_ms) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::milliseconds(std::max(0L, timeout_ms));
  if (open_) {
    for (;;) {
      collect_open();
      if (!fresh_.empty() || open_pending_.empty()) break;
      const long left = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count());
      if (left <= 0) break;
      backend_->wait(std::min(left, 2L));
    }
    std::vector<uint64_t> out = std::move(fresh_);
    fresh_.clear();
    return out;
  }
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
  if (running_ || open_) backend_->cancel();
  open_ = false;
  open_pending_.clear();
  running_ = false;
  queued_.clear();
  done_.clear();
  fresh_.clear();
  in_flight_ = 0;
}

}  // namespace evo::sim
