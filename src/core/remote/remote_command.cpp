#include "remote_command.h"

#include "core/protocol/utf8.h"
#include "core/remote/json.h"

namespace axis {

bool build_request_json(const RemoteRequest& request, uint32_t index, double timestamp, std::string& out,
                        std::string* error) {
    auto fail = [error](const char* why) {
        if (error) {
            *error = why;
        }
        return false;
    };
    if (request.command.empty() || !is_valid_utf8(request.command)) {
        return fail("the command name is empty or not UTF-8");
    }
    if (!is_valid_utf8(request.avatar_name)) {
        return fail("the avatar name is not valid UTF-8");
    }
    for (const auto& [key, value] : request.params) {
        if (!is_valid_utf8(key) || !is_valid_utf8(value)) {
            return fail("a parameter is not valid UTF-8");
        }
    }
    out.clear();
    out += "{\"Command\":";
    json_append_string(out, request.command);
    out += ",\"Index\":";
    json_append_uint(out, index);
    out += ",\"TimeStamp\":";
    json_append_number(out, timestamp);
    out += ",\"Type\":\"Command\"";
    if (request.device_radio) {
        out += ",\"DeviceRadio\":";
        json_append_number(out, double(*request.device_radio));
    }
    if (!request.avatar_name.empty()) {
        out += ",\"AvatarName\":";
        json_append_string(out, request.avatar_name);
    }
    for (const auto& [key, value] : request.params) {
        out += ',';
        json_append_string(out, key);
        out += ':';
        json_append_string(out, value);
    }
    out += '}';
    return true;
}

std::string_view to_string(RemoteReplyType type) {
    switch (type) {
    case RemoteReplyType::Response:
        return "Response";
    case RemoteReplyType::Progress:
        return "Progress";
    case RemoteReplyType::Result:
        return "Result";
    case RemoteReplyType::Notify:
        return "Notify";
    case RemoteReplyType::Command:
        return "Command";
    case RemoteReplyType::Unknown:
        break;
    }
    return "Unknown";
}

namespace {

std::optional<int64_t> integer(const JsonValue& v, std::string_view key, int64_t min, int64_t max) {
    int64_t out;
    if (v.get_integer(key, min, max, out)) {
        return out;
    }
    return std::nullopt;
}

} // namespace

bool parse_remote_message(std::string_view json, RemoteReply& out, std::string* error) {
    JsonValue v;
    if (!parse_json(json, v, error)) {
        return false;
    }
    if (!v.is_object()) {
        if (error) {
            *error = "not a JSON object";
        }
        return false;
    }
    out = RemoteReply{};
    v.get_string("Type", out.type_text);
    if (out.type_text == "Response") {
        out.type = RemoteReplyType::Response;
    } else if (out.type_text == "Progress") {
        out.type = RemoteReplyType::Progress;
    } else if (out.type_text == "Result") {
        out.type = RemoteReplyType::Result;
    } else if (out.type_text == "Notify") {
        out.type = RemoteReplyType::Notify;
    } else if (out.type_text == "Command") {
        out.type = RemoteReplyType::Command;
    }
    v.get_string("Command", out.command);
    if (auto index = integer(v, "Index", 0, 0xFFFFFFFFll)) {
        out.index = uint32_t(*index);
    }
    out.code = integer(v, "Code", INT64_C(-9007199254740991), INT64_C(9007199254740991));
    v.get_string("Message", out.message);
    v.get_string("ExtraType", out.extra_type);
    v.get_string("Pose", out.pose);
    out.countdown = integer(v, "Countdown", -1000000, 1000000);
    out.progress = integer(v, "Progress", -1000000, 1000000);
    if (const JsonValue* poses = v.find("Poses"); poses && poses->type == JsonValue::Type::Array) {
        for (const JsonValue& p : poses->items) {
            if (p.type == JsonValue::Type::String) {
                out.poses.push_back(p.string);
            }
        }
    }
    if (out.type == RemoteReplyType::Notify) {
        for (const JsonMember& m : v.members) {
            if (m.value.is_object()) {
                out.notify = m.key;
                m.value.get_string("TakeDir", out.take_dir);
                m.value.get_string("TakeName", out.take_name);
                m.value.get_string("Suffix", out.suffix);
                break;
            }
        }
    }
    v.get_string("TakeName", out.take_name_param);
    v.get_string("RunModel", out.run_model);
    v.get_string("Operation", out.operation);
    v.get_string("AvatarName", out.avatar_name);
    return true;
}

} // namespace axis
