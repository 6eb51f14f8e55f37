// Wall-clock time per stage of a pipeline: a scoped timer that adds the seconds of its
// scope to a counter, and a named, ordered list of such counters for reports.
#pragma once

#include <chrono>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace fabcore {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the seconds from its construction to its destruction (or to stop()) to `total`.
class StageTimer {
public:
  explicit StageTimer(double& total) : total_(&total), start_(Clock::now()) {}
  ~StageTimer() { stop(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  // Adds the time so far and stops counting; later calls add nothing.
  void stop() {
    if (total_ == nullptr) return;
    *total_ += seconds_since(start_);
    total_ = nullptr;
  }

private:
  double* total_;
  Clock::time_point start_;
};

// Seconds per named stage, in the order the stages first appear.
class StageSeconds {
public:
  void add(const std::string& name, double seconds) { slot(name) += seconds; }
  // The counter of `name` (created at zero), for a StageTimer.
  // Counters stay where they are when later stages are added.
  double& slot(const std::string& name) {
    for (auto& stage : stages_)
      if (stage.first == name) return stage.second;
    stages_.emplace_back(name, 0.0);
    return stages_.back().second;
  }
  double total() const {
    double sum = 0.0;
    for (const auto& stage : stages_) sum += stage.second;
    return sum;
  }
  std::vector<std::pair<std::string, double>> list() const { return {stages_.begin(), stages_.end()}; }

private:
  std::deque<std::pair<std::string, double>> stages_;
};

}  // namespace fabcore
