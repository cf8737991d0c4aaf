// axis-mocap bench [--quick] [--only GROUP]
#include "args.h"
#include "bench.h"
#include "command.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>

namespace axis::cli {

static std::vector<std::pair<std::string_view, BenchFn>>& benches() {
    static std::vector<std::pair<std::string_view, BenchFn>> all;
    return all;
}

RegisterBench::RegisterBench(std::string_view group, BenchFn fn) {
    benches().push_back({group, fn});
}

static int run_bench(int argc, char** argv) {
    bool quick = false;
    std::string only_group;
    ArgParser args("bench", "[--quick] [--only GROUP]",
                   "Benchmarks, one JSON object per line, each a ratio against a baseline measured in the\n"
                   "same process.");
    args.flag("--quick", "fewer iterations (a smoke test)", quick);
    args.text("--only", "GROUP", "only this group (e.g. protocol, net, retarget)", only_group);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    const std::string_view only = only_group;
    auto all = benches();
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [group, fn] : all) {
        if (!only.empty() && group != only) {
            continue;
        }
        std::vector<BenchResult> results;
        fn(results, quick);
        for (const auto& r : results) {
            double ratio = r.baseline_ns_per_op > 0 ? r.ns_per_op / r.baseline_ns_per_op : 0;
            std::printf("{\"name\":\"%s\",\"ns_per_op\":%.2f,\"baseline\":\"%s\",\"baseline_ns_per_op\":%.2f,"
                        "\"ratio\":%.3f%s%s}\n",
                        r.name.c_str(), r.ns_per_op, r.baseline.c_str(), r.baseline_ns_per_op, ratio,
                        r.extra_json.empty() ? "" : ",", r.extra_json.c_str());
            std::fflush(stdout);
        }
    }
    return 0;
}

AXIS_CLI_COMMAND(bench, "bench", "bench [--quick] [--only GROUP]   benchmarks, one JSON object per line",
                 run_bench);

} // namespace axis::cli
