#include "json.h"

#include "core/protocol/utf8.h"

#include <charconv>
#include <cmath>

namespace axis {

namespace {

struct Parser {
    const char* p;
    const char* end;
    std::string* error;

    bool fail(const char* why) {
        if (error) {
            *error = why;
        }
        return false;
    }

    void skip_ws() {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) {
            ++p;
        }
    }

    bool literal(const char* word, size_t n) {
        if (size_t(end - p) < n || std::string_view(p, n) != std::string_view(word, n)) {
            return fail("invalid literal");
        }
        p += n;
        return true;
    }

    static void append_utf8(std::string& out, uint32_t cp) {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
    }

    bool hex4(uint32_t& out) {
        if (end - p < 4) {
            return fail("truncated \\u escape");
        }
        out = 0;
        for (int i = 0; i < 4; ++i) {
            char c = *p++;
            out <<= 4;
            if (c >= '0' && c <= '9') {
                out |= uint32_t(c - '0');
            } else if (c >= 'a' && c <= 'f') {
                out |= uint32_t(c - 'a' + 10);
            } else if (c >= 'A' && c <= 'F') {
                out |= uint32_t(c - 'A' + 10);
            } else {
                return fail("bad hex digit in \\u escape");
            }
        }
        return true;
    }

    // One UTF-8 sequence starting at p (validated: no overlongs, no surrogates, <= U+10FFFF).
    bool utf8(std::string& out) {
        const size_t len = utf8_sequence_length(reinterpret_cast<const unsigned char*>(p), size_t(end - p));
        if (len == 0) {
            return fail("invalid UTF-8");
        }
        out.append(p, len);
        p += len;
        return true;
    }

    bool string(std::string& out) {
        ++p; // opening quote
        out.clear();
        while (p < end) {
            char c = *p;
            if (c == '"') {
                ++p;
                return true;
            }
            if (static_cast<unsigned char>(c) < 0x20) {
                return fail("control character in string");
            }
            if (c == '\\') {
                if (++p >= end) {
                    break;
                }
                char e = *p++;
                switch (e) {
                case '"':
                case '\\':
                case '/':
                    out += e;
                    break;
                case 'b':
                    out += '\b';
                    break;
                case 'f':
                    out += '\f';
                    break;
                case 'n':
                    out += '\n';
                    break;
                case 'r':
                    out += '\r';
                    break;
                case 't':
                    out += '\t';
                    break;
                case 'u': {
                    uint32_t cp;
                    if (!hex4(cp)) {
                        return false;
                    }
                    if (cp >= 0xDC00 && cp <= 0xDFFF) {
                        return fail("lone low surrogate");
                    }
                    if (cp >= 0xD800 && cp <= 0xDBFF) {
                        uint32_t lo;
                        if (end - p < 2 || p[0] != '\\' || p[1] != 'u') {
                            return fail("lone high surrogate");
                        }
                        p += 2;
                        if (!hex4(lo)) {
                            return false;
                        }
                        if (lo < 0xDC00 || lo > 0xDFFF) {
                            return fail("lone high surrogate");
                        }
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    }
                    append_utf8(out, cp);
                    break;
                }
                default:
                    return fail("bad escape in string");
                }
            } else if (static_cast<unsigned char>(c) >= 0x80) {
                if (!utf8(out)) {
                    return false;
                }
            } else {
                out += c;
                ++p;
            }
        }
        return fail("unterminated string");
    }

    bool number(double& out) {
        const char* start = p;
        if (p < end && *p == '-') {
            ++p;
        }
        if (p >= end) {
            return fail("bad number");
        }
        if (*p == '0') {
            ++p;
        } else if (*p >= '1' && *p <= '9') {
            while (p < end && *p >= '0' && *p <= '9') {
                ++p;
            }
        } else {
            return fail("bad number");
        }
        if (p < end && *p == '.') {
            ++p;
            if (p >= end || *p < '0' || *p > '9') {
                return fail("bad number");
            }
            while (p < end && *p >= '0' && *p <= '9') {
                ++p;
            }
        }
        if (p < end && (*p == 'e' || *p == 'E')) {
            ++p;
            if (p < end && (*p == '+' || *p == '-')) {
                ++p;
            }
            if (p >= end || *p < '0' || *p > '9') {
                return fail("bad number");
            }
            while (p < end && *p >= '0' && *p <= '9') {
                ++p;
            }
        }
        // from_chars: locale-independent (Godot may have set a locale with a decimal comma).
        auto r = std::from_chars(start, p, out);
        if (r.ec == std::errc::result_out_of_range) {
            // Valid JSON all the same (RFC 8259 sets no range): below the smallest double it
            // reads as 0, beyond the largest as infinity (which no integer look-up accepts).
            const bool negative = *start == '-';
            out = decimal_magnitude(start + (negative ? 1 : 0), p) < 0 ? 0.0 : HUGE_VAL;
            out = negative ? -out : out;
            return true;
        }
        if (r.ec != std::errc() || r.ptr != p) {
            return fail("bad number");
        }
        return true;
    }

    // The decimal exponent of the leading digit of a syntactically valid, non-zero JSON number
    // without its sign ("123.4" -> 2, "0.05e-3" -> -5), saturated far beyond any double.
    static int64_t decimal_magnitude(const char* b, const char* e) {
        const char* q = b;
        int64_t mag = 0;
        if (*q == '0') {
            ++q;
            int64_t zeros = 0;
            if (q < e && *q == '.') {
                for (++q; q < e && *q == '0'; ++q) {
                    ++zeros;
                }
            }
            mag = -(zeros + 1);
        } else {
            for (; q < e && *q >= '0' && *q <= '9'; ++q) {
                mag = mag < 100000000 ? mag + 1 : mag;
            }
            --mag;
        }
        while (q < e && *q != 'e' && *q != 'E') {
            ++q;
        }
        if (q < e) {
            ++q;
            const bool neg = q < e && *q == '-';
            if (q < e && (*q == '+' || *q == '-')) {
                ++q;
            }
            int64_t x = 0;
            for (; q < e; ++q) {
                x = x < 100000000 ? x * 10 + (*q - '0') : x;
            }
            mag += neg ? -x : x;
        }
        return mag;
    }

    bool value(JsonValue& out, size_t depth) {
        skip_ws();
        if (p >= end) {
            return fail("unexpected end of text");
        }
        out = JsonValue{};
        switch (*p) {
        case '{': {
            if (depth >= kMaxJsonDepth) {
                return fail("nesting too deep");
            }
            out.type = JsonValue::Type::Object;
            ++p;
            skip_ws();
            if (p < end && *p == '}') {
                ++p;
                return true;
            }
            for (;;) {
                skip_ws();
                if (p >= end || *p != '"') {
                    return fail("expected a key string");
                }
                JsonMember m;
                if (!string(m.key)) {
                    return false;
                }
                if (out.find(m.key)) {
                    return fail("duplicate key");
                }
                skip_ws();
                if (p >= end || *p != ':') {
                    return fail("expected ':'");
                }
                ++p;
                if (!value(m.value, depth + 1)) {
                    return false;
                }
                out.members.push_back(std::move(m));
                skip_ws();
                if (p < end && *p == ',') {
                    ++p;
                    continue;
                }
                if (p < end && *p == '}') {
                    ++p;
                    return true;
                }
                return fail("expected ',' or '}'");
            }
        }
        case '[': {
            if (depth >= kMaxJsonDepth) {
                return fail("nesting too deep");
            }
            out.type = JsonValue::Type::Array;
            ++p;
            skip_ws();
            if (p < end && *p == ']') {
                ++p;
                return true;
            }
            for (;;) {
                out.items.emplace_back();
                if (!value(out.items.back(), depth + 1)) {
                    return false;
                }
                skip_ws();
                if (p < end && *p == ',') {
                    ++p;
                    continue;
                }
                if (p < end && *p == ']') {
                    ++p;
                    return true;
                }
                return fail("expected ',' or ']'");
            }
        }
        case '"':
            out.type = JsonValue::Type::String;
            return string(out.string);
        case 't':
            out.type = JsonValue::Type::Bool;
            out.boolean = true;
            return literal("true", 4);
        case 'f':
            out.type = JsonValue::Type::Bool;
            return literal("false", 5);
        case 'n':
            return literal("null", 4);
        default:
            out.type = JsonValue::Type::Number;
            return number(out.number);
        }
    }
};

} // namespace

const JsonValue* JsonValue::find(std::string_view key) const {
    for (const JsonMember& m : members) {
        if (m.key == key) {
            return &m.value;
        }
    }
    return nullptr;
}

bool JsonValue::get_string(std::string_view key, std::string& out) const {
    const JsonValue* v = find(key);
    if (!v || v->type != Type::String) {
        return false;
    }
    out = v->string;
    return true;
}

bool JsonValue::get_number(std::string_view key, double& out) const {
    const JsonValue* v = find(key);
    if (!v || v->type != Type::Number) {
        return false;
    }
    out = v->number;
    return true;
}

bool JsonValue::get_integer(std::string_view key, int64_t min, int64_t max, int64_t& out) const {
    double d;
    if (!get_number(key, d) || d != std::floor(d) || d < double(min) || d > double(max)) {
        return false;
    }
    out = int64_t(d);
    return true;
}

bool parse_json(std::string_view text, JsonValue& out, std::string* error) {
    if (text.size() > kMaxJsonText) {
        if (error) {
            *error = "JSON text too long";
        }
        return false;
    }
    Parser parser{text.data(), text.data() + text.size(), error};
    if (!parser.value(out, 0)) {
        return false;
    }
    parser.skip_ws();
    if (parser.p != parser.end) {
        return parser.fail("trailing bytes after the JSON value");
    }
    return true;
}

void json_append_string(std::string& out, std::string_view text) {
    static const char hex[] = "0123456789abcdef";
    out += '"';
    for (char c : text) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\r':
            out += "\\r";
            break;
        case '\t':
            out += "\\t";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                out += "\\u00";
                out += hex[(c >> 4) & 0xF];
                out += hex[c & 0xF];
            } else {
                out += c;
            }
        }
    }
    out += '"';
}

void json_append_number(std::string& out, double value) {
    if (!std::isfinite(value)) {
        out += "null"; // JSON has no NaN or infinity
        return;
    }
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, r.ptr);
}

void json_append_uint(std::string& out, uint64_t value) {
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, r.ptr);
}

} // namespace axis
