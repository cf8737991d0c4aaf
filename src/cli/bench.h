// `axis-mocap bench`: every benchmark prints one JSON line
// {"name","ns_per_op","baseline","baseline_ns_per_op","ratio"} so results compare against a
// baseline measured in the same process, never against a wall-clock threshold.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis::cli {

struct BenchResult {
    std::string name;
    double ns_per_op = 0;
    std::string baseline; // what the ratio is against, e.g. "memcpy_1480B"
    double baseline_ns_per_op = 0;
    std::string extra_json; // optional extra members, e.g. "\"p99_us\":12.3" (no braces)
};

using BenchFn = void (*)(std::vector<BenchResult>& out, bool quick);

struct RegisterBench {
    RegisterBench(std::string_view group, BenchFn fn);
};

// Nanoseconds per call of `op`, the best of several timed batches (robust to noise).
template <class Op> double measure_ns(Op&& op, uint64_t iterations_hint = 0, double batch_seconds = 0.05) {
    using clock = std::chrono::steady_clock;
    uint64_t n = iterations_hint ? iterations_hint : 1;
    // Calibrate the batch size to about batch_seconds.
    for (;;) {
        auto t0 = clock::now();
        for (uint64_t i = 0; i < n; ++i) {
            op();
        }
        double s = std::chrono::duration<double>(clock::now() - t0).count();
        if (s >= batch_seconds || n >= (uint64_t(1) << 40)) {
            break;
        }
        n *= s > 0 ? std::max<uint64_t>(2, uint64_t(batch_seconds / s)) : 16;
    }
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        auto t0 = clock::now();
        for (uint64_t i = 0; i < n; ++i) {
            op();
        }
        double ns = std::chrono::duration<double, std::nano>(clock::now() - t0).count() / double(n);
        best = ns < best ? ns : best;
    }
    return best;
}

// Keeps the optimiser from deleting benchmarked work.
template <class T> inline void do_not_optimize(const T& value) {
    asm volatile("" : : "r,m"(value) : "memory");
}

} // namespace axis::cli

#define AXIS_BENCH(ident, group, fn) static ::axis::cli::RegisterBench ident##_bench_registration(group, fn)
