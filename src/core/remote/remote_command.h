// The requests and replies of the remote-control channel as plain structs, and their JSON
// (protocol.md §14). Requests are exact (what Noitom's SDK sends); replies are read leniently:
// a missing or oddly typed key is reported as absent, never trusted and never fatal.
#pragma once

#include "core/protocol/utf8.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

// The wire spelling of each command, including Noitom's "Recored".
namespace remote_command {
constexpr std::string_view kStartCapture = "StartCapture";
constexpr std::string_view kStopCapture = "StopCapture";
constexpr std::string_view kZeroPosition = "ZeroPosition";
constexpr std::string_view kCalibrateMotion = "CalibrateMotion";
constexpr std::string_view kStartRecording = "StartRecored";
constexpr std::string_view kStopRecording = "StopRecored";
constexpr std::string_view kResumeOriginalPosture = "ResumeOriginalPosture";
} // namespace remote_command

struct RemoteRequest {
    std::string command;     // wire name, e.g. "ZeroPosition"
    std::string avatar_name; // optional target selector ("AvatarName")
    std::optional<int64_t> device_radio;
    // Other string parameters, in order: TakeName, RunModel, Operation, ExtraFlag, ...
    std::vector<std::pair<std::string, std::string>> params;
};

// The JSON text of a request: Type, Command, Index, TimeStamp, then the parameters.
// False (with a reason) when a string is not valid UTF-8 or the command is empty.
bool build_request_json(const RemoteRequest& request, uint32_t index, double timestamp, std::string& out,
                        std::string* error = nullptr);

enum class RemoteReplyType : uint8_t { Response, Progress, Result, Notify, Command, Unknown };
std::string_view to_string(RemoteReplyType type);

struct RemoteReply {
    RemoteReplyType type = RemoteReplyType::Unknown;
    std::string type_text; // as sent, for Unknown
    std::string command;
    std::optional<uint32_t> index;
    // Result
    std::optional<int64_t> code;
    std::string message;
    // Progress
    std::string extra_type; // "PreparePoses", "PreparePose", "PoseCollect", or other
    std::vector<std::string> poses;
    std::string pose;
    std::optional<int64_t> countdown;
    std::optional<int64_t> progress;
    // Notify: "RecordStarted", "RecordStoped" (sic), "RecordFinished", or other
    std::string notify;
    std::string take_dir, take_name, suffix;
    // Command (the simulator reads requests with the same parser)
    std::string take_name_param, run_model, operation, avatar_name;
};

// False (with a reason) when the text is not a JSON object. Anything else parses, with what
// is missing left empty; type Unknown when Type is absent or not one of the above.
bool parse_remote_message(std::string_view json, RemoteReply& out, std::string* error = nullptr);

} // namespace axis
