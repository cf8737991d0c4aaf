// The remote-control channel's own JSON reader/writer and message framing (protocol.md §14).
#include "core/remote/json.h"
#include "core/remote/remote_command.h"
#include "core/remote/remote_message.h"
#include "protocol/protocol_fixtures.h"

#include <doctest/doctest.h>

#include <cmath>
#include <utility>

using namespace axis;
using namespace axis::test;

TEST_CASE("json: accepts RFC 8259 values and decodes escapes and UTF-8") {
    JsonValue v;
    REQUIRE(parse_json(
        R"( {"a":[1,-2.5e3,0.125,true,false,null],"b":"x\"\\\/\b\f\n\r\t\u00e9\ud83d\ude00","c":{}} )", v));
    REQUIRE(v.is_object());
    const JsonValue* a = v.find("a");
    REQUIRE(a);
    REQUIRE(a->items.size() == 6);
    CHECK(a->items[1].number == -2500.0);
    CHECK(a->items[2].number == 0.125);
    CHECK(a->items[3].boolean);
    CHECK(a->items[5].type == JsonValue::Type::Null);
    std::string b;
    REQUIRE(v.get_string("b", b));
    CHECK(b == "x\"\\/\b\f\n\r\t\xC3\xA9\xF0\x9F\x98\x80");
    REQUIRE(parse_json("\"\xE6\x8C\x87\xE4\xBB\xA4\"", v)); // raw UTF-8 (Chinese) passes through
    CHECK(v.string == "\xE6\x8C\x87\xE4\xBB\xA4");
    int64_t i = 0;
    REQUIRE(parse_json(R"({"Index":4294967295,"f":1.5})", v));
    CHECK(v.get_integer("Index", 0, 0xFFFFFFFFll, i));
    CHECK(i == 4294967295ll);
    CHECK_FALSE(v.get_integer("f", 0, 10, i));
    CHECK_FALSE(v.get_integer("missing", 0, 10, i));
}

TEST_CASE("json: every valid number is accepted, out of double range too") {
    // RFC 8259 sets no range: below the smallest double reads as 0, beyond the largest as infinity.
    const std::pair<const char*, double> cases[] = {
        {"1e-400", 0.0},       {"-1e-400", -0.0},  {"0.0001e-320", 0.0},   {"1e999", HUGE_VAL},
        {"-1e999", -HUGE_VAL}, {"1000e-402", 0.0}, {"2.5e-310", 2.5e-310}, {"0.000e-99999", 0.0}};
    for (const auto& [text, want] : cases) {
        JsonValue v;
        std::string error;
        REQUIRE_MESSAGE(parse_json(text, v, &error), text);
        CHECK_MESSAGE(v.number == want, text);
        CHECK_MESSAGE(std::signbit(v.number) == std::signbit(want), text);
    }
    JsonValue v;
    REQUIRE(parse_json("{\"Code\":1e999,\"Index\":1e-400}", v));
    int64_t n = 5;
    CHECK(!v.get_integer("Code", INT64_MIN, INT64_MAX, n)); // infinity is no integer
    CHECK(v.get_integer("Index", 0, 10, n));
    CHECK(n == 0);
}

TEST_CASE("json: rejects everything that is not exactly one JSON value") {
    const char* bad[] = {"",
                         " ",
                         "{",
                         "}",
                         "[1,]",
                         "{\"a\":1,}",
                         "{\"a\" 1}",
                         "{a:1}",
                         "'x'",
                         "01",
                         "1.",
                         ".5",
                         "-",
                         "1e",
                         "+1",
                         "NaN",
                         "Infinity",
                         "tru",
                         "nul",
                         "\"abc",
                         "\"\\x\"",
                         "\"\\u12G4\"",
                         "\"\\ud800\"",
                         "\"\\udc00\"",
                         "\"\\ud800\\u0041\"",
                         "\"a\tb\"",
                         "{\"a\":1}{",
                         "{\"a\":1} x",
                         "{\"a\":1,\"a\":2}",
                         "\"\xC0\xAF\"",
                         "\"\xED\xA0\x80\"",
                         "\"\xF5\x80\x80\x80\"",
                         "\"\xE6\x8C\"",
                         "\"\x80\""};
    for (const char* text : bad) {
        JsonValue v;
        std::string error;
        CHECK_MESSAGE(!parse_json(text, v, &error), text);
        CHECK_MESSAGE(!error.empty(), text);
    }
}

TEST_CASE("json: nesting depth is capped, so deep input fails fast instead of overflowing the stack") {
    std::string deep(kMaxJsonDepth, '[');
    deep += std::string(kMaxJsonDepth, ']');
    JsonValue v;
    CHECK(parse_json(deep, v));
    std::string deeper(100000, '[');
    std::string error;
    CHECK_FALSE(parse_json(deeper, v, &error));
    CHECK(error == "nesting too deep");
}

TEST_CASE("json: the writer's strings and numbers read back identically") {
    std::string out;
    json_append_string(out, std::string("a\"b\\c\n\x01\xC3\xA9", 9));
    json_append_number(out.append(","), -1644312004.9694314);
    JsonValue v;
    REQUIRE(parse_json("[" + out + "]", v));
    CHECK(v.items[0].string == std::string("a\"b\\c\n\x01\xC3\xA9", 9));
    CHECK(v.items[1].number == -1644312004.9694314);
}

TEST_CASE("remote message: the documented zero-position request, byte for byte") {
    // protocol.md §14: 104 bytes, df d4 4a 00 5e 00 00 00, the 94-byte text, df e4.
    RemoteRequest r;
    r.command = std::string(remote_command::kZeroPosition);
    std::string json;
    REQUIRE(build_request_json(r, 2143083897u, -1644312004.9694314, json));
    CHECK(
        json ==
        R"({"Command":"ZeroPosition","Index":2143083897,"TimeStamp":-1644312004.9694314,"Type":"Command"})");
    Bytes msg;
    REQUIRE(encode_remote_message(json, msg));
    REQUIRE(msg.size() == 104);
    CHECK(Bytes(msg.begin(), msg.begin() + 8) == from_hex("df d4 4a 00 5e 00 00 00"));
    CHECK(msg[102] == 0xdf);
    CHECK(msg[103] == 0xe4);
    RemoteScanResult s = scan_remote_message(msg.data(), msg.size());
    REQUIRE(s.status == RemoteScan::Message);
    CHECK(s.size == 104);
    CHECK(remote_message_json(msg.data(), s.size) == json);
    for (size_t n = 0; n < msg.size(); ++n) {
        CHECK(scan_remote_message(msg.data(), n).status == RemoteScan::NeedMore);
    }
}

TEST_CASE("remote message: parameters, and strings that are not UTF-8 are refused") {
    RemoteRequest r;
    r.command = std::string(remote_command::kStartRecording);
    r.avatar_name = "chr00";
    r.params = {{"TakeName", "take \"1\""}};
    std::string json;
    REQUIRE(build_request_json(r, 7, 0, json));
    RemoteReply parsed;
    REQUIRE(parse_remote_message(json, parsed));
    CHECK(parsed.type == RemoteReplyType::Command);
    CHECK(parsed.command == "StartRecored");
    CHECK(parsed.index == 7u);
    CHECK(parsed.take_name_param == "take \"1\"");
    CHECK(parsed.avatar_name == "chr00");
    r.params = {{"TakeName", "\xFF"}};
    std::string error;
    CHECK_FALSE(build_request_json(r, 8, 0, json, &error));
    CHECK(!error.empty());
}

TEST_CASE("remote message: bad subtype, zero or huge N and a missing trailer are not messages") {
    Bytes msg;
    REQUIRE(encode_remote_message(R"({"Type":"Response"})", msg));
    Bytes bad = msg;
    bad[2] = 0x4B;
    CHECK(scan_remote_message(bad.data(), bad.size()).status == RemoteScan::Invalid);
    CHECK(scan_remote_message(bad.data(), 4).status == RemoteScan::Invalid); // decided early
    bad = msg;
    bad[4] = bad[5] = bad[6] = bad[7] = 0xFF; // N = 4 GiB
    CHECK(scan_remote_message(bad.data(), bad.size()).status == RemoteScan::Invalid);
    bad = msg;
    bad[4] = bad[5] = bad[6] = bad[7] = 0;
    CHECK(scan_remote_message(bad.data(), bad.size()).status == RemoteScan::Invalid);
    bad = msg;
    bad.back() = 0xE5;
    CHECK(scan_remote_message(bad.data(), bad.size()).status == RemoteScan::Invalid);
    CHECK_FALSE(encode_remote_message(std::string(kMaxRemoteJsonBytes + 1, ' '), bad));
}

TEST_CASE("remote message reader: any chunking, garbage and a huge N between messages") {
    Bytes stream = from_hex("00 11 df df d4");
    Bytes a, b, huge = from_hex("df d4 4a 00 ff ff ff 7f");
    encode_remote_message(R"({"Type":"Command","Command":"A","Index":1})", a);
    encode_remote_message(R"({"Type":"Command","Command":"B","Index":2})", b);
    stream.insert(stream.end(), a.begin(), a.end());
    stream.insert(stream.end(), huge.begin(), huge.end());
    stream.insert(stream.end(), b.begin(), b.end());
    for (size_t chunk : {size_t(1), size_t(3), size_t(7), stream.size()}) {
        RemoteMessageReader reader;
        std::vector<std::string> got;
        for (size_t off = 0; off < stream.size(); off += chunk) {
            reader.feed(stream.data() + off, std::min(chunk, stream.size() - off));
            std::string_view json;
            while (reader.next(json)) {
                got.emplace_back(json);
            }
        }
        REQUIRE(got.size() == 2);
        CHECK(got[0].find("\"A\"") != std::string::npos);
        CHECK(got[1].find("\"B\"") != std::string::npos);
        CHECK(reader.stats().bytes_skipped == 5 + huge.size());
    }
}

namespace {
struct Collected {
    std::vector<std::string> json;
    static void sink(void* self, const uint8_t* m, size_t n) {
        static_cast<Collected*>(self)->json.emplace_back(remote_message_json(m, n));
    }
};
} // namespace

TEST_CASE("framer: 0xD4DF messages between frames go to the sink, and a huge N loses no frame") {
    Bytes f1, f2, f3, reply, huge = from_hex("df d4 4a 00 00 00 00 40"); // N = 1 GiB
    encode_bvh(make_bvh(true, false, 0, "chr00", 1), f1);
    encode_bvh(make_bvh(true, false, 0, "chr00", 2), f2);
    encode_bvh(make_bvh(true, false, 0, "chr00", 3), f3);
    encode_remote_message(R"({"Type":"Response","Command":"ZeroPosition","Index":5})", reply);
    Bytes stream = f1;
    stream.insert(stream.end(), reply.begin(), reply.end());
    stream.insert(stream.end(), f2.begin(), f2.end());
    stream.insert(stream.end(), huge.begin(), huge.end());
    stream.insert(stream.end(), f3.begin(), f3.end());
    stream.insert(stream.end(), reply.begin(), reply.end());
    for (size_t chunk : {size_t(1), size_t(13), size_t(1000), stream.size()}) {
        Framer framer;
        Collected c;
        framer.set_remote_sink(&Collected::sink, &c);
        std::vector<uint32_t> frames;
        RawFrame raw;
        for (size_t off = 0; off < stream.size(); off += chunk) {
            framer.feed(stream.data() + off, std::min(chunk, stream.size() - off));
            while (framer.next(raw)) {
                AnyFrame any;
                REQUIRE(decode(raw, any));
                frames.push_back(any.frame_index());
            }
        }
        CHECK(frames == std::vector<uint32_t>{1, 2, 3});
        REQUIRE(c.json.size() == 2);
        CHECK(c.json[0] == R"({"Type":"Response","Command":"ZeroPosition","Index":5})");
        CHECK(framer.stats().remote_messages == 2);
        CHECK(framer.stats().bytes_skipped == huge.size());
    }
}
