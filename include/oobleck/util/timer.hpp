// Wall-clock accumulators for the cost breakdown every run reports (assembly,
// factorization, solves). Not a profiler.
#pragma once

#include <chrono>

namespace oobleck {

class WallTimer {
 public:
  WallTimer() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Adds the lifetime of the scope to an accumulator.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& sink) : sink_(sink) {}
  ~ScopedTimer() { sink_ += timer_.seconds(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& sink_;
  WallTimer timer_;
};

struct CostBreakdown {
  double assembly = 0, factorization = 0, solves = 0;
  long factorizations = 0, solve_calls = 0, iterative_iterations = 0;
};

}  // namespace oobleck
