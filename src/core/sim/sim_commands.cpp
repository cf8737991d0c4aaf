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
// Queued messages of one calibration: the pose list, countdown and collection per pose, Result.
constexpr size_t kCalibrationMessages = 1 + std::size(kCalibrationPoses) * (kCountdown + kCollectSteps) + 1;
constexpr uint32_t kMaxTakeNames = 10000;     // scene, scene-2, ... scene-10000
constexpr int64_t kTakePollNs = 5'000'000;    // a Result waiting for the take writer
constexpr int64_t kTakeWatchNs = 100'000'000; // a take recording: is it losing chunks?

uint32_t code(SimResult r) {
    return uint32_t(r);
}

// "N chunks, B bytes", and what was lost and why.
std::string take_summary(const AsyncCaptureWriter::Status& st) {
    std::string s = std::to_string(st.chunks) + " chunks, " + std::to_string(st.bytes) + " bytes";
    if (st.lost) {
        s += "; " + std::to_string(st.lost) + " chunks lost (the writer did not keep up)";
    }
    if (!st.error.empty()) {
        s += "; " + st.error;
    }
    return s;
}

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
    commands_ = malformed_ = overloaded_ = incomplete_takes_ = 0;
    start_ = stop_ = Pending{};
    next_default_take_ = 1;
    take_poll_ns_ = INT64_MAX;
}

void SimCommands::log(const std::string& line) const {
    if (log_) {
        log_(line);
    }
}

void SimCommands::close() {
    if (take_.active()) {
        // Healthy disks finish in milliseconds; a blocked writer must not hold up a shutdown.
        const bool closed =
            take_.finish_within(AsyncCaptureWriter::kCloseGraceMs / 4, AsyncCaptureWriter::kCloseGraceMs);
        const AsyncCaptureWriter::Status st = take_.status();
        if (!closed || !st.ok()) {
            ++incomplete_takes_;
        }
        if (closed && !st.path.empty()) {
            log("take '" + st.path + "' closed at shutdown: " + take_summary(st));
        } else if (!closed) {
            log("take '" + (st.path.empty() ? take_path_ : st.path) +
                "' abandoned at shutdown: its writer is blocked (" + std::to_string(st.queued) +
                " chunks not written); the file is incomplete");
        }
    }
    take_.reset();
    start_ = stop_ = Pending{};
    take_poll_ns_ = INT64_MAX;
}

void SimCommands::queue(int64_t due_ns, const std::string& json, bool calibration) {
    Queued q;
    q.due_ns = due_ns;
    q.calibration = calibration;
    encode_remote_message(json, q.bytes);
    auto at = std::upper_bound(queue_.begin(), queue_.end(), due_ns,
                               [](int64_t due, const Queued& e) { return due < e.due_ns; });
    queue_.insert(at, std::move(q));
}

bool SimCommands::calibrating() const {
    return std::any_of(queue_.begin(), queue_.end(), [](const Queued& q) { return q.calibration; });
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
                         int64_t due_ns, bool calibration) {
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
    queue(due_ns, j, calibration);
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
    if (queue_.size() + 2 + kCalibrationMessages > kMaxQueuedReplies) {
        ++overloaded_; // a flood faster than the replies go out: bounded, counted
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
        result(cmd, index, code(SimResult::UnknownCommand), "unknown command", now);
        return;
    }
    if (cmd == rc::kZeroPosition || cmd == rc::kResumeOriginalPosture) {
        if (sim_ && cmd == rc::kZeroPosition) {
            sim_->zero_position(msg.avatar_name);
        }
        result(cmd, index, 0, "", now);
    } else if (cmd == rc::kCalibrateMotion) {
        if (msg.operation == "Cancel") {
            cancel_calibration(index, now);
            return;
        }
        if (calibrating()) {
            result(cmd, index, code(SimResult::CalibrationRunning), "a calibration is already running", now);
            return;
        }
        calibration_index_ = index;
        int64_t t = now;
        std::string j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
        json_append_uint(j, index);
        j += ",\"ExtraType\":\"PreparePoses\",\"Poses\":[";
        for (size_t i = 0; i < std::size(kCalibrationPoses); ++i) {
            j += i ? "," : "";
            json_append_string(j, kCalibrationPoses[i]);
        }
        j += "]}";
        queue(t, j, true);
        for (const char* pose : kCalibrationPoses) {
            for (int c = kCountdown; c >= 1; --c) {
                t += step;
                j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
                json_append_uint(j, index);
                j += ",\"ExtraType\":\"PreparePose\",\"Pose\":";
                json_append_string(j, pose);
                j += ",\"Countdown\":" + std::to_string(c) + "}";
                queue(t, j, true);
            }
            for (int k = 1; k <= kCollectSteps; ++k) {
                t += step;
                j = "{\"Type\":\"Progress\",\"Command\":\"CalibrateMotion\",\"Index\":";
                json_append_uint(j, index);
                j += ",\"ExtraType\":\"PoseCollect\",\"Pose\":";
                json_append_string(j, pose);
                j += ",\"Progress\":" + std::to_string(100 * k / kCollectSteps) + "}";
                queue(t, j, true);
            }
        }
        t += step;
        result(cmd, index, 0, "", t, true);
    } else if (cmd == rc::kStartRecording) {
        start_take(index, msg.take_name_param, now);
    } else if (cmd == rc::kStopRecording) {
        stop_take(index, now);
    } else {
        result(cmd, index, 0, "", now); // StartCapture / StopCapture: nothing to simulate
    }
}

// The running calibration ends with a Cancelled Result and nothing more of its sequence; the
// Cancel request itself succeeds.
void SimCommands::cancel_calibration(uint32_t index, int64_t now) {
    const std::string cmd(remote_command::kCalibrateMotion);
    if (!calibrating()) {
        result(cmd, index, code(SimResult::NothingToCancel), "no calibration is running", now);
        return;
    }
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [](const Queued& q) { return q.calibration; }),
                 queue_.end());
    result(cmd, calibration_index_, code(SimResult::Cancelled), "cancelled", now);
    result(cmd, index, 0, "", now);
}

void SimCommands::start_take(uint32_t index, const std::string& requested, int64_t now) {
    const std::string cmd(remote_command::kStartRecording);
    if (take_.active() || start_.waiting || stop_.waiting) {
        result(cmd, index, code(SimResult::AlreadyRecording), "already recording", now);
        return;
    }
    if (!requested.empty() && !safe_take_name(requested)) {
        result(cmd, index, code(SimResult::BadTakeName), "take name is not a plain file name", now);
        return;
    }
    // A name in use is never reused: "scene" goes on as scene-2, scene-3, ...; the default
    // take<N> goes on counting through the run, past files of earlier runs.
    take_default_ = requested.empty();
    if (take_default_) {
        take_name_for_ = [first = next_default_take_](uint32_t attempt) {
            return "take" + std::to_string(uint64_t(first) + attempt);
        };
    } else {
        take_name_for_ = [requested](uint32_t attempt) {
            return attempt == 0 ? requested : requested + "-" + std::to_string(uint64_t(attempt) + 1);
        };
    }
    const std::string dir = cfg_.take_dir.empty() ? std::string() : cfg_.take_dir + "/";
    std::string error;
    if (!take_.start([dir, name_for = take_name_for_](uint32_t a) { return dir + name_for(a) + ".axcap"; },
                     kMaxTakeNames, transport_, CaptureCreate::New, &error)) {
        result(cmd, index, code(SimResult::TakeFailed), error, now);
        return;
    }
    take_name_.clear();
    take_path_.clear();
    stoped_notified_ = false;
    take_lost_logged_ = 0;
    start_ = Pending{true, index, now, 0};
    take_poll_ns_ = now;
}

void SimCommands::stop_take(uint32_t index, int64_t now) {
    const std::string cmd(remote_command::kStopRecording);
    if (!take_.active() || stop_.waiting) {
        result(cmd, index, code(SimResult::NotRecording), "not recording", now);
        return;
    }
    take_.finish();
    if (!start_.waiting) {
        notify("RecordStoped", now); // sic, as Noitom's SDK spells it
        stoped_notified_ = true;
    }
    stop_ = Pending{true, index, now, take_.status().chunks};
    take_poll_ns_ = now;
}

// Turns what the take writer did into notifications and Results.
void SimCommands::poll_take(int64_t now) {
    if (!start_.waiting && !stop_.waiting && !take_.active()) {
        take_poll_ns_ = INT64_MAX;
        return;
    }
    if (!start_.waiting && !stop_.waiting && take_.lost() == take_lost_logged_) {
        take_poll_ns_ = now + kTakeWatchNs; // recording, nothing to report: no allocation
        return;
    }
    const AsyncCaptureWriter::Status st = take_.status();
    using State = AsyncCaptureWriter::State;
    if (start_.waiting) {
        const std::string cmd(remote_command::kStartRecording);
        if (!st.path.empty()) {
            start_.waiting = false;
            take_path_ = st.path;
            take_name_ = take_name_for_(st.attempt);
            if (take_default_) {
                next_default_take_ += st.attempt + 1;
            }
            notify("RecordStarted", now);
            result(cmd, start_.index, 0, take_path_, now);
            log("take '" + take_path_ + "' recording");
            if (stop_.waiting && !stoped_notified_) {
                notify("RecordStoped", now);
                stoped_notified_ = true;
            }
        } else if (st.state == State::Finished) {
            start_.waiting = false;
            result(cmd, start_.index, code(SimResult::TakeFailed), st.error, now);
            log("take not started: " + st.error);
            take_.reset();
        } else if (now - start_.since_ns >= kTakeStallNs) {
            start_.waiting = false;
            const std::string why = "opening the take did not finish in " +
                                    std::to_string(kTakeStallNs / 1000000000) +
                                    " s (a FIFO or a hung disk?); abandoned";
            result(cmd, start_.index, code(SimResult::TakeFailed), why, now);
            log("take not started: " + why);
            ++incomplete_takes_;
            take_.abandon();
            take_.reset();
        }
        if (!start_.waiting && take_path_.empty() && stop_.waiting) {
            stop_.waiting = false;
            result(std::string(remote_command::kStopRecording), stop_.index, code(SimResult::NotRecording),
                   "not recording: the take did not start", now);
        }
    }
    if (!start_.waiting && !take_path_.empty() && st.lost > take_lost_logged_) {
        if (take_lost_logged_ == 0) {
            log("take '" + take_path_ + "' is losing chunks: its writer does not keep up (" +
                (st.error.empty() ? std::string("a blocked or slow disk?") : st.error) + ")");
        }
        take_lost_logged_ = st.lost;
    }
    if (stop_.waiting && !start_.waiting) {
        const std::string cmd(remote_command::kStopRecording);
        if (st.chunks != stop_.chunks) {
            stop_.chunks = st.chunks;
            stop_.since_ns = now;
        }
        if (st.state == State::Finished) {
            stop_.waiting = false;
            if (st.ok()) {
                notify("RecordFinished", now);
                result(cmd, stop_.index, 0, take_path_, now);
                log("take '" + take_path_ + "' finished: " + take_summary(st));
            } else {
                const std::string why = "the take '" + take_path_ + "' is incomplete: " + take_summary(st);
                result(cmd, stop_.index, code(SimResult::TakeFailed), why, now);
                log(why);
                ++incomplete_takes_;
            }
            take_.reset();
        } else if (now - stop_.since_ns >= kTakeStallNs) {
            stop_.waiting = false;
            const std::string why =
                "the take '" + take_path_ +
                "' writer is blocked (a FIFO or a hung disk?): " + std::to_string(st.queued) +
                " chunks not written; abandoned, the file is incomplete";
            result(cmd, stop_.index, code(SimResult::TakeFailed), why, now);
            log(why);
            ++incomplete_takes_;
            take_.abandon();
            take_.reset();
        }
    }
    take_poll_ns_ = start_.waiting || stop_.waiting ? now + kTakePollNs
                    : take_.active()                ? now + kTakeWatchNs
                                                    : INT64_MAX;
}

bool SimCommands::take(int64_t now_ns, std::vector<uint8_t>& out) {
    out.clear();
    if (now_ns >= take_poll_ns_) {
        poll_take(now_ns);
    }
    while (!queue_.empty() && queue_.front().due_ns <= now_ns) {
        out.insert(out.end(), queue_.front().bytes.begin(), queue_.front().bytes.end());
        queue_.pop_front();
    }
    return !out.empty();
}

int64_t SimCommands::next_due_ns() const {
    return std::min(queue_.empty() ? INT64_MAX : queue_.front().due_ns, take_poll_ns_);
}

void SimCommands::on_stream(const uint8_t* data, size_t size, int64_t now_ns) {
    take_.push(now_ns, data, size); // refused (and counted lost) when the writer does not keep up
}

} // namespace axis
