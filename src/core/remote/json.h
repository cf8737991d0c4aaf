// A small strict JSON (RFC 8259) reader and writer for the remote-control channel. Strict on
// purpose: a reply that is not exactly JSON is counted as malformed, never guessed at. Bounded:
// nesting depth and input size are capped, so any input costs at most linear time and memory.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

struct JsonMember;

struct JsonValue {
    enum class Type : uint8_t { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    bool boolean = false;
    double number = 0;
    std::string string;
    std::vector<JsonValue> items;    // Array
    std::vector<JsonMember> members; // Object, in text order (duplicate keys are rejected)

    bool is_object() const { return type == Type::Object; }
    // The member called `key` of an object, or nullptr.
    const JsonValue* find(std::string_view key) const;
    // Typed look-ups on an object: false when the key is missing or of another type.
    bool get_string(std::string_view key, std::string& out) const;
    bool get_number(std::string_view key, double& out) const;
    // A number that is an integer in [min, max].
    bool get_integer(std::string_view key, int64_t min, int64_t max, int64_t& out) const;
};

struct JsonMember {
    std::string key;
    JsonValue value;
};

constexpr size_t kMaxJsonDepth = 32;
constexpr size_t kMaxJsonText = 1 << 20;

// Parses exactly one JSON value (whitespace around it allowed). False with a reason on anything
// else: bad syntax, invalid UTF-8, lone surrogates, duplicate keys, depth above kMaxJsonDepth,
// trailing bytes.
bool parse_json(std::string_view text, JsonValue& out, std::string* error = nullptr);

// Writer helpers: append a quoted, escaped string / a number in shortest round-trip form.
void json_append_string(std::string& out, std::string_view text);
void json_append_number(std::string& out, double value);
void json_append_uint(std::string& out, uint64_t value);

} // namespace axis
