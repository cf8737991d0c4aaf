// Request tracking of the remote-control channel: matching on (Command, Index), stages,
// timeouts, Notify, and counting of everything that does not fit.
#include "core/remote/remote_channel.h"
#include "core/remote/request_tracker.h"

#include <doctest/doctest.h>

using namespace axis;

namespace {
constexpr int64_t kMs = 1000000;
std::string reply(const char* type, const char* command, uint32_t index, const char* extra = "") {
    return std::string("{\"Type\":\"") + type + "\",\"Command\":\"" + command +
           "\",\"Index\":" + std::to_string(index) + extra + "}";
}
} // namespace

TEST_CASE("tracker: unique indices, Response then Result, matched on Command and Index") {
    RequestTracker t(0xFFFFFFFEu);
    uint32_t a = t.add("ZeroPosition", 0);
    uint32_t b = t.add("StopRecored", 0);
    uint32_t c = t.add("StartCapture", 0);
    CHECK(a == 0xFFFFFFFEu);
    CHECK(b == 0xFFFFFFFFu);
    CHECK(c == 1u); // 0 is skipped on wrap-around
    std::vector<RemoteEvent> ev;
    t.on_message(reply("Response", "ZeroPosition", a), 2 * kMs, ev);
    t.on_message(reply("Response", "StopRecored", a), 2 * kMs, ev); // right Index, wrong Command
    t.on_message(reply("Result", "ZeroPosition", a, R"(,"Code":0,"Message":"","TimeStamp":1.5)"), 5 * kMs,
                 ev);
    t.on_message(reply("Result", "ZeroPosition", a, R"(,"Code":0,"Message":"","TimeStamp":1.5)"), 6 * kMs,
                 ev);
    REQUIRE(ev.size() == 2);
    CHECK(ev[0].stage == RemoteStage::Response);
    CHECK(ev[0].id == a);
    CHECK(ev[0].elapsed_ms == 2.0);
    CHECK(ev[1].stage == RemoteStage::Result);
    CHECK(ev[1].code == 0);
    CHECK(ev[1].elapsed_ms == 5.0);
    CHECK(t.stats().unmatched == 2); // the wrong Command, and the Result after the final one
    CHECK(t.pending() == 2);
}

TEST_CASE("tracker: calibration progress carries the pose list, countdown and collect progress") {
    RequestTracker t;
    uint32_t id = t.add("CalibrateMotion", 0);
    std::vector<RemoteEvent> ev;
    t.on_message(reply("Progress", "CalibrateMotion", id, R"(,"ExtraType":"PreparePoses","Poses":["A","T"])"),
                 1, ev);
    t.on_message(
        reply("Progress", "CalibrateMotion", id, R"(,"ExtraType":"PreparePose","Pose":"A","Countdown":3)"), 2,
        ev);
    t.on_message(
        reply("Progress", "CalibrateMotion", id, R"(,"ExtraType":"PoseCollect","Pose":"A","Progress":50)"), 3,
        ev);
    t.on_message(reply("Result", "CalibrateMotion", id, R"(,"Code":7,"Message":"\u00e9chec")"), 4, ev);
    REQUIRE(ev.size() == 4);
    CHECK(ev[0].extra_type == "PreparePoses");
    CHECK(ev[0].poses == std::vector<std::string>{"A", "T"});
    CHECK(ev[1].pose == "A");
    CHECK(ev[1].value == 3);
    CHECK(ev[1].poses.size() == 2);
    CHECK(ev[2].value == 50);
    CHECK(ev[3].code == 7);
    CHECK(ev[3].message == "\xC3\xA9"
                           "chec");
    CHECK(t.pending() == 0);
}

TEST_CASE("tracker: silence for the timeout reports no reply; each reply restarts the clock") {
    RequestTracker t;
    t.set_timeout_ms(100);
    uint32_t a = t.add("ZeroPosition", 0);
    uint32_t b = t.add("CalibrateMotion", 0);
    std::vector<RemoteEvent> ev;
    t.on_message(reply("Response", "CalibrateMotion", b), 80 * kMs, ev);
    ev.clear();
    t.expire(99 * kMs, ev);
    CHECK(ev.empty());
    t.expire(100 * kMs, ev);
    REQUIRE(ev.size() == 1);
    CHECK(ev[0].id == a);
    CHECK(ev[0].stage == RemoteStage::NoReply);
    CHECK(ev[0].code == -1);
    t.expire(180 * kMs, ev);
    REQUIRE(ev.size() == 2);
    CHECK(ev[1].id == b);
    CHECK(t.stats().timeouts == 2);
    // A late reply is unmatched, never an error.
    t.on_message(reply("Result", "ZeroPosition", a, R"(,"Code":0)"), 200 * kMs, ev);
    CHECK(ev.size() == 2);
    CHECK(t.stats().unmatched == 1);
}

TEST_CASE("tracker: Notify is surfaced; malformed, odd and unknown messages are counted, never fatal") {
    RequestTracker t;
    uint32_t id = t.add("StartRecored", 0);
    std::vector<RemoteEvent> ev;
    t.on_message(R"({"Type":"Notify","RecordStarted":{"TakeDir":"D:/takes","TakeName":"t1","Suffix":"raw"}})",
                 1, ev);
    REQUIRE(ev.size() == 1);
    CHECK(ev[0].stage == RemoteStage::Notify);
    CHECK(ev[0].notify == "RecordStarted");
    CHECK(ev[0].take_dir == "D:/takes");
    CHECK(ev[0].take_name == "t1");
    CHECK(ev[0].suffix == "raw");
    const char* odd[] = {
        "not json",
        "[1,2]",
        "{\"Type\":\"Response\"",
        "", // malformed: 4
        "{}",
        "{\"Type\":\"Banana\"}",
        "{\"Type\":5}",                                                         // unknown: 3
        "{\"Type\":\"Response\",\"Command\":\"StartRecored\"}",                 // no Index
        "{\"Type\":\"Response\",\"Command\":\"StartRecored\",\"Index\":\"1\"}", // Index a string
        "{\"Type\":\"Response\",\"Command\":\"StartRecored\",\"Index\":-1}",
        "{\"Type\":\"Response\",\"Command\":\"StartRecored\",\"Index\":1e300}", // unmatched: 4
    };
    for (const char* m : odd) {
        t.on_message(m, 2, ev);
    }
    CHECK(ev.size() == 1);
    CHECK(t.stats().malformed == 4);
    CHECK(t.stats().unknown == 3);
    CHECK(t.stats().unmatched == 4);
    // A Result without Code, Message or TimeStamp (Noitom's SDK crashes on it) still finishes.
    t.on_message(reply("Result", "StartRecored", id), 3, ev);
    REQUIRE(ev.size() == 2);
    CHECK(ev[1].stage == RemoteStage::Result);
    CHECK(ev[1].code == -1);
}

TEST_CASE("tracker: a bounded number of pending requests") {
    RequestTracker t;
    for (size_t i = 0; i < RequestTracker::kMaxPending; ++i) {
        REQUIRE(t.add("ZeroPosition", 0) != 0);
    }
    CHECK(t.add("ZeroPosition", 0) == 0);
}

TEST_CASE("channel: a Notify flood never pushes out the Result; what is dropped is counted") {
    RemoteChannel ch;
    RemoteRequest req;
    req.command = "ZeroPosition";
    const uint32_t id = ch.request(req, 0);
    REQUIRE(id != 0);
    RemoteChannel::Outgoing out;
    REQUIRE(ch.take_outgoing(out));
    ch.on_json(reply("Response", "ZeroPosition", id), kMs);
    for (int i = 0; i < 5000; ++i) {
        ch.on_json(R"({"Type":"Notify","RecordStarted":{"TakeName":"t"}})", 2 * kMs);
    }
    ch.on_json(reply("Result", "ZeroPosition", id, R"(,"Code":0,"Message":"")"), 3 * kMs);
    std::vector<RemoteStage> stages;
    size_t notifies = 0;
    RemoteEvent ev;
    while (ch.poll(ev)) {
        if (ev.stage == RemoteStage::Notify) {
            ++notifies;
        } else {
            stages.push_back(ev.stage);
        }
    }
    CHECK(stages == std::vector<RemoteStage>{RemoteStage::Response, RemoteStage::Result});
    CHECK(notifies == RemoteChannel::kMaxNotifies);
    CHECK(ch.stats().notifies_dropped == 5000 - RemoteChannel::kMaxNotifies);
    CHECK(ch.stats().replies_dropped == 0);
}

TEST_CASE("tracker: a request whose reply was rejected times out saying why") {
    RequestTracker t(7);
    const uint32_t a = t.add("ZeroPosition", 0);
    std::vector<RemoteEvent> ev;
    t.on_message(R"({"Type":"Result","Command":"ZeroPosition","Index":7,"Index":7,"Code":0})", kMs, ev);
    t.expire(4000 * kMs, ev);
    REQUIRE(ev.size() == 1);
    CHECK(ev[0].id == a);
    CHECK(ev[0].stage == RemoteStage::NoReply);
    CHECK(ev[0].message.find("duplicate key") != std::string::npos);
    CHECK(t.stats().malformed == 1);
}
