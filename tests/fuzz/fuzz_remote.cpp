// libFuzzer target: the remote-control channel's JSON parser, message reader and request
// tracker on arbitrary bytes. Beyond "no crash, no UB, bounded": a parsed value written back
// by the writer parses to the same strings, and the message reader gives the same messages
// whatever the chunking.
#include "core/remote/json.h"
#include "core/remote/remote_message.h"
#include "core/remote/request_tracker.h"

#include <cstdlib>
#include <string>
#include <vector>

using namespace axis;

namespace {

// Rewrites a parsed value with the writer; only strings, numbers and structure are compared.
void write(const JsonValue& v, std::string& out) {
    switch (v.type) {
    case JsonValue::Type::Null:
        out += "null";
        break;
    case JsonValue::Type::Bool:
        out += v.boolean ? "true" : "false";
        break;
    case JsonValue::Type::Number:
        json_append_number(out, v.number);
        break;
    case JsonValue::Type::String:
        json_append_string(out, v.string);
        break;
    case JsonValue::Type::Array:
        out += '[';
        for (size_t i = 0; i < v.items.size(); ++i) {
            out += i ? "," : "";
            write(v.items[i], out);
        }
        out += ']';
        break;
    case JsonValue::Type::Object:
        out += '{';
        for (size_t i = 0; i < v.members.size(); ++i) {
            out += i ? "," : "";
            json_append_string(out, v.members[i].key);
            out += ':';
            write(v.members[i].value, out);
        }
        out += '}';
        break;
    }
}

std::vector<std::string> read_all(const uint8_t* data, size_t size, size_t chunk) {
    RemoteMessageReader reader;
    std::vector<std::string> out;
    for (size_t off = 0; off < size; off += chunk) {
        reader.feed(data + off, chunk < size - off ? chunk : size - off);
        std::string_view json;
        while (reader.next(json)) {
            out.emplace_back(json);
        }
    }
    return out;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    JsonValue v;
    if (parse_json(text, v)) {
        std::string again;
        write(v, again);
        JsonValue back;
        std::string twice;
        if (!parse_json(again, back)) {
            std::abort();
        }
        write(back, twice);
        if (twice != again) {
            std::abort();
        }
    }
    // Framing: whole buffer vs. 1-byte and 7-byte chunks.
    const auto whole = read_all(data, size, size ? size : 1);
    if (read_all(data, size, 1) != whole || read_all(data, size, 7) != whole) {
        std::abort();
    }
    // Every message through a tracker with a few pending requests: counted, never fatal.
    RequestTracker tracker(1);
    for (const char* c : {"ZeroPosition", "CalibrateMotion", "StartRecored"}) {
        tracker.add(c, 0);
    }
    std::vector<RemoteEvent> events;
    tracker.on_message(text, 1, events);
    for (const std::string& m : whole) {
        tracker.on_message(m, 2, events);
    }
    tracker.expire(INT64_MAX / 2, events);
    if (tracker.pending() != 0 || events.size() > 3 + whole.size() + 1 + 3) {
        std::abort();
    }
    return 0;
}
