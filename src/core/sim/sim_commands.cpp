#include "sim_commands.h"

#include "core/remote/json.h"
#include "core/remote/remote_command.h"
#include "core/remote/remote_message.h"
#include "core/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <climits>

namespace axis {

bool parse_sim_command_mode(const std::string& text, SimCommandMode& out) {
    if (text == "answer") {
        out = SimCommandMode::Answer;
    } else if (text == "refuse") {
        out = SimCommandMode::Refuse;
    } else if (text == "silent") {
        out = SimCommandMode::Silent;
    } else {
        return false;
    }
    return true;
}

namespace {
// Pose names are not known from any capture of Axis Studio; these are placeholders.
const char* const kCalibrationPoses[] = {"APose", "TPose"};
constexpr int kCountdown = 3;
constexpr int kCollectSteps = 4; // progress 25, 50, 75, 100

double wall_seconds() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool safe_take_name(const std::string& name) {
    if (name.empty() || name.size() > 128 || name == "." || name == ".." || !is_valid_utf8(name)) {
        return false;
    }
    for (char c : name) {
        if (c == '/' || c == '\\' || c == ':' || static_cast<unsigned char>(c) < 0x20) {
            return false;
        }
    }
    return true;
}
} // namespace

SimCommands::~SimCommands() {
    close();
}

void SimCommands::configure(const SimCommandsConfig& config, Simulator* sim, CaptureTransport transport) {
    close();
    cfg_ = config;
    cfg_.step_ms = std::max(1, cfg_.step_ms);
    sim_ = sim;
    transport_ = transport;
    queue_.clear();
    commands_ = malformed_ = 0;
    calibration_busy_until_ = 0;
}

void SimCommands::close() {
    if (capture_.is_open()) {
        capture_.close();
    }
}

void SimCommands::queue(int64_t due_ns, const std::string& json) {
    Queued q;
    q.due_ns = due_ns;
    encode_remote_message(json, q.bytes);
    auto at = std::upper_bound(queue_.begin(), queue_.end(), due_ns,
                               [](int64_t due, const Queued& e) { return due < e.due_ns; });
    queue_.insert(at, std::move(q));
}

void SimCommands::reply(std::string_view type, std::string_view command, uint32_t index, int64_t due_ns) {
    std::string j = "{\"Type\":";
    json_append_string(j, type);
    j += ",\"Command\":";
    json_append_string(j, command);
    j += ",\"Index\":";
    json_append_uint(j, index);
    j += '}';
    queue(due_ns, j);
}

void SimCommands::result(std::string_view command, uint32_t index, int64_t code, std::string_view message,
                         int64_t due_ns) {
    std::string j = "{\"Type\":\"Result\",\"Command\":";
    json_append_string(j, command);
    j += ",\"Index\":";
    json_append_uint(j, index);
    j += ",\"Code\":";
    json_append_number(j, double(code));
    j += ",\"Message\":";
    json_append_string(j, message);
    j += ",\"TimeStamp\":";
    json_append_number(j, wall_seconds());
    j += '}';
    queue(due_ns, j);
}

void SimCommands::notify(std::string_view what, int64_t due_ns) {
    std::string j = "{\"Type\":\"Notify\",";
    json_append_string(j, what);
    j += ":{\"TakeDir\":";
    json_append_string(j, cfg_.take_dir.empty() ? "." : cfg_.take_dir);
    j += ",\"TakeName\":";
    json_append_string(j, take_name_);
    j += ",\"Suffix\":\"axcap\"}}";
    queue(due_ns, j);
}

void SimCommands::handle(std::string_view json, int64_t now) {
    RemoteReply msg;
    if (!parse_remote_message(json, msg) || msg.type != RemoteReplyType::Command || !msg.index) {
        ++malformed_;
        return;
    }
    ++commands_;
    if (cfg_.mode == SimCommandMode::Silent) {
        return;
    }
    const uint32_t index = *msg.index;
    const std::string& cmd = msg.command;
    namespace rc = remote_command;
    const bool known = cmd == rc::kStartCapture || cmd == rc::kStopCapture || cmd == rc::kZeroPosition ||
                       cmd == rc::kCalibrateMotion || cmd == rc::kStartRecording ||
                       cmd == rc::kStopRecording || cmd == rc::kResumeOriginalPosture;
    reply("Response", cmd, index, now);
    const int64_t step = int64_t(cfg_.step_ms) * 1000000;
    if (cfg_.mode == SimCommandMode::Refuse) {
        result(cmd, index, cfg_.refuse_code, "refused by the simulator", now);
        return;
    }
    if (!known) {
        result(cmd, index, 2, "unknown command", now);
        return;
    }
    if (cmd == rc::kZeroPosition || cmd == rc::kResumeOriginalPosture) {
        if (sim_ && cmd == rc::kZeroPosition) {
            sim_->zero_position(msg.avatar_name);
        }
        result(cmd, index, 0, "", now);
    } else if (cmd == rc::kCalibrateMotion) {
        if (msg.operation == "Cancel") {
            calibration_busy_until_ = 0;
            result(cmd, index, 0, "cancelled", now);
            return;
        }
        if (now < calibration_busy_until_) {
            result(cmd, index, 3, "a calibration is already running", now);
            return;
        }
        int64_t t = now;
        std::string j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
        json_append_uint(j, index);
        j += ",\"ExtraType\":\"PreparePoses\",\"Poses\":[";
        for (size_t i = 0; i < std::size(kCalibrationPoses); ++i) {
            j += i ? "," : "";
            json_append_string(j, kCalibrationPoses[i]);
        }
        j += "]}";
        queue(t, j);
        for (const char* pose : kCalibrationPoses) {
            for (int c = kCountdown; c >= 1; --c) {
                t += step;
                j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
                json_append_uint(j, index);
                j += ",\"ExtraType\":\"PreparePose\",\"Pose\":";
                json_append_string(j, pose);
                j += ",\"Countdown\":" + std::to_string(c) + "}";
                queue(t, j);
            }
            for (int k = 1; k <= kCollectSteps; ++k) {
                t += step;
                j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
                json_append_uint(j, index);
                j += ",\"ExtraType\":\"PoseCollect\",\"Pose\":";
                json_append_string(j, pose);
                j += ",\"Progress\":" + std::to_string(100 * k / kCollectSteps) + "}";
                queue(t, j);
            }
        }
        t += step;
        calibration_busy_until_ = t;
        result(cmd, index, 0, "", t);
    } else if (cmd == rc::kStartRecording) {
        if (capture_.is_open()) {
            result(cmd, index, 4, "already recording", now);
            return;
        }
        std::string name = msg.take_name_param;
        if (name.empty()) {
            name = "take" + std::to_string(commands_);
        }
        if (!safe_take_name(name)) {
            result(cmd, index, 5, "take name is not a plain file name", now);
            return;
        }
        std::string path = (cfg_.take_dir.empty() ? std::string() : cfg_.take_dir + "/") + name + ".axcap";
        std::string error;
        if (!capture_.open(path, transport_, &error)) {
            result(cmd, index, 6, error, now);
            return;
        }
        take_name_ = name;
        notify("RecordStarted", now);
        result(cmd, index, 0, "", now);
    } else if (cmd == rc::kStopRecording) {
        if (!capture_.is_open()) {
            result(cmd, index, 7, "not recording", now);
            return;
        }
        notify("RecordStoped", now); // sic, as Noitom's SDK spells it
        std::string error;
        const bool ok = capture_.close(&error);
        if (ok) {
            notify("RecordFinished", now);
        }
        result(cmd, index, ok ? 0 : 6, ok ? "" : error, now);
    } else {
        result(cmd, index, 0, "", now); // StartCapture / StopCapture: nothing to simulate
    }
}

bool SimCommands::take(int64_t now_ns, std::vector<uint8_t>& out) {
    out.clear();
    while (!queue_.empty() && queue_.front().due_ns <= now_ns) {
        out.insert(out.end(), queue_.front().bytes.begin(), queue_.front().bytes.end());
        queue_.pop_front();
    }
    return !out.empty();
}

int64_t SimCommands::next_due_ns() const {
    return queue_.empty() ? INT64_MAX : queue_.front().due_ns;
}

void SimCommands::on_stream(const uint8_t* data, size_t size, int64_t now_ns) {
    if (capture_.is_open()) {
        capture_.write(now_ns, 0, 0, data, size);
    }
}

} // namespace axis
