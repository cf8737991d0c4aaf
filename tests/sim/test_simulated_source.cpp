// SimulatedSource: the simulator and its remote control behind net/byte_source.h, which is all
// the receiver sees of a simulated session.
#include "core/net/receiver.h"
#include "core/remote/remote_command.h"
#include "core/remote/remote_message.h"
#include "core/sim/simulated_source.h"
#include "core/sim/simulator.h"
#include "support/remote_replies.h"

#include <algorithm>
#include <cstdint>
#include <doctest/doctest.h>
#include <string>
#include <vector>

using namespace axis;

namespace {

SimulatorConfig two_performers() {
    SimulatorConfig c;
    c.avatar_count = 2;
    c.rate_hz = 120;
    c.with_calc = true;
    return c;
}

std::vector<uint8_t> request(std::string_view name, uint32_t index) {
    std::vector<uint8_t> bytes;
    REQUIRE(encode_remote_message(test::command(name, index), bytes));
    return bytes;
}

} // namespace

TEST_CASE("simulated source: its chunks are the simulator's batches, bytes, due times and senders") {
    const SimulatorConfig config = two_performers();
    std::string error;
    SimulatedSource source;
    REQUIRE_MESSAGE(source.open(config, &error), error);
    Simulator reference;
    REQUIRE(reference.open(config));
    SimBatch batch;
    SourceChunk chunk;
    for (int i = 0; i < 50; ++i) {
        CAPTURE(i);
        REQUIRE(source.next(chunk));
        REQUIRE(reference.next(batch));
        CHECK(chunk.due_ns == batch.due_ns);
        CHECK(chunk.source_ipv4 == batch.source_ipv4);
        CHECK(chunk.source_port == batch.source_port);
        REQUIRE(chunk.size == batch.bytes.size());
        CHECK(std::vector<uint8_t>(chunk.data, chunk.data + chunk.size) == batch.bytes);
        source.streamed(chunk, 0);
    }
    std::vector<uint8_t> out;
    CHECK_FALSE(source.replies(int64_t(1) << 40, out)); // nothing asked, nothing answered
    CHECK(out.empty());
    source.close();
}

TEST_CASE("simulated source: requests in any chunking, the replies out as stream bytes") {
    SimulatorConfig config = two_performers();
    config.commands.step_ms = 1;
    SimulatedSource source;
    REQUIRE(source.open(config, nullptr));
    std::vector<uint8_t> bytes = request(remote_command::kZeroPosition, 7);
    const std::vector<uint8_t> second = request(remote_command::kZeroPosition, 8);
    bytes.insert(bytes.end(), second.begin(), second.end());
    // Split inside the first message's header and inside the second one's JSON.
    const size_t cuts[] = {0, 3, bytes.size() - 9, bytes.size()};
    for (int i = 0; i < 3; ++i) {
        source.request(bytes.data() + cuts[i], cuts[i + 1] - cuts[i], 1000);
    }
    std::vector<RemoteReply> got;
    std::vector<uint8_t> out;
    for (int64_t now = 1000; got.size() < 4 && now < int64_t(10) * 1000 * 1000 * 1000;) {
        if (source.replies(now, out)) {
            for (const RemoteReply& r : test::parse_replies(out)) {
                got.push_back(r);
            }
        }
        now = std::max(now + 1, source.next_reply_ns());
    }
    REQUIRE(got.size() == 4); // a Response and a Result for each
    for (const RemoteReply& r : got) {
        CHECK(r.command == remote_command::kZeroPosition);
        REQUIRE(r.index.has_value());
    }
    CHECK(got[0].type == RemoteReplyType::Response);
    CHECK(*got[0].index == 7);
    CHECK(got.back().type == RemoteReplyType::Result);
    CHECK(*got.back().index == 8);
    CHECK(got.back().code == 0);
}

TEST_CASE("simulated session: a source that cannot open, or none, fails start() with the reason") {
    SimulatorConfig config;
    config.source = SimSource::BvhFile;
    config.path = "tests/no_such_motion.bvh";
    std::string direct;
    CHECK(simulated_source(config)(&direct) == nullptr);
    CHECK_FALSE(direct.empty());

    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    rc.source = simulated_source(config);
    Receiver rx;
    std::string error;
    CHECK_FALSE(rx.start(rc, &error));
    CHECK(error == direct);
    CHECK_FALSE(rx.running());

    rc.source = nullptr;
    error.clear();
    CHECK_FALSE(rx.start(rc, &error));
    CHECK(error.find("needs a source") != std::string::npos);

    rc.source = simulated_source(two_performers()); // and the same receiver then starts
    CHECK(rx.start(rc, &error));
    CHECK(rx.running());
    rx.stop();
}
