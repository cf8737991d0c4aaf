// The bounds of receiver and simulator settings (receiver_config.h, simulator_config.h): the core
// keeps every setting within them, whatever it is given.
#include "core/net/receiver_config.h"
#include "core/sim/simulator.h"

#include <climits>
#include <doctest/doctest.h>
#include <string>

using namespace axis;

TEST_CASE("receiver config: clamp_to_limits brings each bounded setting into its bounds") {
    ReceiverConfig below;
    below.max_avatars = 0;
    below.stale_timeout_ms = 1;
    below.reconnect_max_ms = -5;
    below.reconnect_min_ms = -5;
    below.command_timeout_ms = 0;
    clamp_to_limits(below);
    CHECK(below.max_avatars == 1);
    CHECK(below.stale_timeout_ms == kMinStaleTimeoutMs);
    CHECK(below.reconnect_max_ms == kMinReconnectMs);
    CHECK(below.reconnect_min_ms == 1);
    CHECK(below.command_timeout_ms == kMinCommandTimeoutMs);

    ReceiverConfig above;
    above.max_avatars = INT_MAX;
    above.stale_timeout_ms = INT_MAX;
    above.reconnect_max_ms = INT_MAX;
    above.reconnect_min_ms = INT_MAX;
    above.command_timeout_ms = INT_MAX;
    clamp_to_limits(above);
    CHECK(above.max_avatars == kMaxAvatars);
    CHECK(above.stale_timeout_ms == kMaxStaleTimeoutMs);
    CHECK(above.reconnect_max_ms == kMaxReconnectMs);
    CHECK(above.reconnect_min_ms == kMaxReconnectMs); // never above the longest wait
    CHECK(above.command_timeout_ms == kMaxCommandTimeoutMs);

    const ReceiverConfig defaults;
    ReceiverConfig kept = defaults;
    clamp_to_limits(kept);
    CHECK(kept.max_avatars == defaults.max_avatars);
    CHECK(kept.stale_timeout_ms == defaults.stale_timeout_ms);
    CHECK(kept.reconnect_max_ms == defaults.reconnect_max_ms);
    CHECK(kept.reconnect_min_ms == defaults.reconnect_min_ms);
    CHECK(kept.command_timeout_ms == defaults.command_timeout_ms);
    CHECK(defaults.max_avatars == kMaxAvatars); // a receiver holds every avatar a simulator sends
}

TEST_CASE("simulator: open takes rates and avatar counts up to their bounds and refuses beyond") {
    struct Case {
        int rate_hz, avatars;
        bool opens;
        const char* error_names; // a bound the refusal quotes
    };
    const std::string max_rate = std::to_string(kMaxSimRateHz), max_avatars = std::to_string(kMaxSimAvatars);
    const Case cases[] = {
        {kMinSimRateHz, 1, true, ""},
        {kMaxSimRateHz, kMaxSimAvatars, true, ""},
        {kMinSimRateHz - 1, 1, false, max_rate.c_str()},
        {kMaxSimRateHz + 1, 1, false, max_rate.c_str()},
        {60, 0, false, max_avatars.c_str()},
        {60, kMaxSimAvatars + 1, false, max_avatars.c_str()},
    };
    for (const Case& c : cases) {
        CAPTURE(c.rate_hz);
        CAPTURE(c.avatars);
        SimulatorConfig config;
        config.rate_hz = c.rate_hz;
        config.avatar_count = c.avatars;
        Simulator sim;
        std::string error;
        CHECK(sim.open(config, &error) == c.opens);
        CHECK(error.find(c.error_names) != std::string::npos);
    }
}
