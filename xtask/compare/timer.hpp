// The timing loop shared by the Pinocchio sides of `cargo xtask bench-compare` (kinematics and
// dynamics): a warm-up, then the median over samples of the time of one call, with the
// optimisation barriers criterion's `black_box` provides on the Rust side.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <vector>

namespace timer {

using Clock = std::chrono::steady_clock;

// A smaller budget than criterion's default (3 s of warm-up, 5 s of measurement) because these
// calls take well under a microsecond: 0.5 s is still millions of calls for the caches and the
// branch predictor to settle, and 50 samples of 10 ms give a stable median, while the timer runs
// twice per round.
constexpr double kWarmUpSeconds = 0.5;
constexpr int kSamples = 50;
constexpr double kSampleSeconds = 0.010;

// Tells the compiler that the memory behind `p`, and every other memory, may be read and changed
// here. This is what criterion's `black_box` does: without it, an optimiser that inlines the whole
// call could notice that `q` never changes and compute the result once instead of once per
// iteration.
inline void clobber(const void *p) { asm volatile("" : : "g"(p) : "memory"); }

// A value every sample reads from the results, so that the calls cannot be removed as dead code.
inline volatile double g_sink = 0.0;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Runs `call` `iterations` times and returns the seconds it took. A template rather than a
// std::function, so that the call is inlined into the loop as criterion's closure is, and the
// timing does not include an indirect call.
template <typename Call> double run_batch(const Call &call, long iterations) {
  const auto start = Clock::now();
  for (long i = 0; i < iterations; ++i) {
    call();
  }
  return seconds_since(start);
}

// The median over samples of the time of one call, in nanoseconds. The warm-up doubles the batch
// until it has run for kWarmUpSeconds; its last rate sizes the batch of a sample, so that each
// sample lasts about kSampleSeconds and the clock's resolution does not matter.
template <typename Call, typename Read> double median_ns(const Call &call, const Read &read) {
  long batch = 1;
  double spent = 0.0;
  double per_call = 0.0;
  while (spent < kWarmUpSeconds) {
    const double t = run_batch(call, batch);
    spent += t;
    per_call = t / static_cast<double>(batch);
    batch *= 2;
  }
  g_sink = g_sink + read();
  const long iterations =
      std::max(1L, static_cast<long>(kSampleSeconds / std::max(per_call, 1e-12)));
  std::vector<double> samples;
  samples.reserve(kSamples);
  for (int s = 0; s < kSamples; ++s) {
    const double t = run_batch(call, iterations);
    g_sink = g_sink + read();
    samples.push_back(t / static_cast<double>(iterations) * 1e9);
  }
  std::sort(samples.begin(), samples.end());
  const size_t n = samples.size();
  return n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

// The body of `main`: runs `run(argc, argv)` and turns an exception (Pinocchio reports a bad
// file or a bad call by throwing) into one line on stderr and exit code 1.
template <typename Run> int guarded_main(const char *program, Run run, int argc, char **argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

} // namespace timer
