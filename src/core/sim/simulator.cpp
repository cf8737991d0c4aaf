#include "simulator.h"

#include "core/io/bvh_file.h"
#include "core/protocol/encoder.h"
#include "core/sim/procedural_motion.h"
#include "core/sim/sensor_layout.h"
#include "core/sim/sim_prop.h"
#include "core/sim/skeleton_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace axis {

bool parse_sim_packet_kind(const std::string& text, SimPacketKind& out) {
    if (text == "bvh" || text == "bvh-b") {
        out = SimPacketKind::BvhB;
    } else if (text == "bvh-a") {
        out = SimPacketKind::BvhA;
    } else if (text == "string") {
        out = SimPacketKind::String;
    } else if (text == "calc") {
        out = SimPacketKind::Calc;
    } else {
        return false;
    }
    return true;
}

bool parse_sim_packets(const std::string& text, SimulatorConfig& config) {
    const size_t plus = text.find('+');
    if (plus == std::string::npos) {
        if (!parse_sim_packet_kind(text, config.kind)) {
            return false;
        }
        config.with_calc = false;
        return true;
    }
    SimPacketKind bvh;
    if (text.compare(plus + 1, std::string::npos, "calc") != 0 ||
        !parse_sim_packet_kind(text.substr(0, plus), bvh) || bvh == SimPacketKind::Calc) {
        return false;
    }
    config.kind = bvh;
    config.with_calc = true;
    return true;
}

namespace {

constexpr Version kCalcVersion{2, 0, 0, 0};
// Timecode of generation B frames (docs/protocol.md §2.6): 30 timecode frames per second, starting
// at 01:00:00:00 as studio timecode usually does (and so never the packed 0 that means "none").
// The rate code's mapping to a rate is unknown, so it is left 0.
constexpr int kTimecodeFps = 30;

Timecode timecode_at(double seconds) {
    const int64_t frames = int64_t(std::floor(seconds * kTimecodeFps + 1e-6));
    const int64_t total_seconds = 3600 + frames / kTimecodeFps;
    Timecode t;
    t.frame = uint16_t(frames % kTimecodeFps);
    t.second = uint8_t(total_seconds % 60);
    t.minute = uint8_t(total_seconds / 60 % 60);
    t.hour = uint8_t(total_seconds / 3600 % 24);
    return t;
}

// The largest UDP payload over IPv4.
constexpr size_t kMaxDatagram = 65507;

// A capture piece as UDP datagrams: as few as fit, each cut at a frame's start, so that every
// datagram holds whole frames and a receiver frames each one alone, whatever else it receives
// between them (one socket sends for every original sender).
void plan_datagrams(const std::vector<CaptureFrameRef>& frames, size_t size, std::vector<SimPacket>& out) {
    size_t begin = 0;
    while (begin < size) {
        size_t end = size;
        if (end - begin > kMaxDatagram) {
            end = begin + kMaxDatagram; // bytes that are no frame may be cut anywhere
            for (const CaptureFrameRef& f : frames) {
                if (f.offset > begin && f.offset <= begin + kMaxDatagram) {
                    end = f.offset;
                }
            }
        }
        out.push_back({uint32_t(begin), uint32_t(end - begin)});
        begin = end;
    }
}

} // namespace

struct Simulator::Impl {
    SimulatorConfig cfg;
    uint64_t tick = 0;
    double period = 1.0 / 60;
    // The skeleton the stream is in: Axis Studio, or Axis Neuron for an Axis Neuron file.
    SkeletonKind skeleton = SkeletonKind::AxisStudio;
    std::vector<std::string> names;
    // BVH file source: the 59 bones' joint in the file (-1 when absent) and its rotation order.
    BvhFile file;
    std::array<int, kBoneCount> file_joint{};
    std::array<RotationOrder, kBoneCount> file_order{};
    std::array<int, kBoneCount> file_first_channel{};
    // Capture source.
    CaptureSource capture;
    CapturePiece piece;
    std::vector<glm::vec3> root_shift; // per avatar, from zero_position()
    // Scratch, reused every batch.
    mutable BvhFrame bvh;
    mutable CalcFrame calc;
    mutable LegacyCalcFrame legacy;

    void pose(int avatar, double seconds, SkeletonPose& out) const {
        raw_pose(avatar, seconds, out);
        if (size_t(avatar) < root_shift.size()) {
            out.offset[0] += root_shift[size_t(avatar)];
        }
    }

    void raw_pose(int avatar, double seconds, SkeletonPose& out) const {
        if (cfg.source != SimSource::BvhFile) {
            procedural_walk(seconds, avatar, out);
            return;
        }
        const BoneTable& table = bone_table(skeleton);
        int row = int(std::floor(seconds / (file.frame_time > 0 ? file.frame_time : period)));
        // Derivatives sample slightly before t = 0, so the row may be negative: wrap or clamp it.
        if (file.frame_count > 0) {
            row = cfg.loop ? ((row % file.frame_count) + file.frame_count) % file.frame_count
                           : std::clamp(row, 0, file.frame_count - 1);
        } else {
            row = 0;
        }
        const float* values = file.frame_count > 0 ? file.frame(row) : nullptr;
        for (int b = 0; b < kBoneCount; ++b) {
            int j = file_joint[size_t(b)];
            out.offset[size_t(b)] = j >= 0 ? file.joints[size_t(j)].offset : table.rest_offsets[size_t(b)];
            out.rotation[size_t(b)] = glm::quat(1, 0, 0, 0);
            if (j < 0 || !values) {
                continue;
            }
            const BvhJoint& joint = file.joints[size_t(j)];
            glm::vec3 rot(0);
            int r = 0;
            const float* v = values + file_first_channel[size_t(b)];
            for (size_t c = 0; c < joint.channels.size(); ++c) {
                switch (joint.channels[c]) {
                case BvhChannel::Xposition:
                    out.offset[size_t(b)].x = v[c];
                    break;
                case BvhChannel::Yposition:
                    out.offset[size_t(b)].y = v[c];
                    break;
                case BvhChannel::Zposition:
                    out.offset[size_t(b)].z = v[c];
                    break;
                default:
                    if (r < 3) {
                        rot[r++] = v[c];
                    }
                    break;
                }
            }
            out.rotation[size_t(b)] = euler_to_quat(rot, file_order[size_t(b)]);
        }
        // Each extra avatar stands a little to the side so they do not overlap.
        out.offset[0].x += 150.0f * float(avatar);
    }

    void fill_bvh(int avatar, uint64_t t, BvhFrame& out) const {
        SkeletonPose p;
        pose(avatar, double(t) * period, p);
        out = BvhFrame{};
        switch (cfg.kind) {
        case SimPacketKind::BvhA:
            out.kind = FrameKind::Bvh;
            out.generation = HeaderGeneration::A;
            out.version = kVersionGenA;
            break;
        case SimPacketKind::String:
            out.kind = FrameKind::BvhString;
            out.generation = HeaderGeneration::None;
            out.version = Version{};
            break;
        default:
            out.kind = FrameKind::Bvh;
            out.generation = HeaderGeneration::B;
            // Axis Neuron's own version and header for an Axis Neuron skeleton (docs/protocol.md §2.1).
            if (skeleton == SkeletonKind::AxisNeuron) {
                out.version = kVersionAxisNeuron;
            } else {
                out.version = kVersionAxisStudio;
                out.raw50 = 1;
            }
            out.timecode = timecode_at(double(t) * period);
            out.raw54 = out.timecode->pack();
            if (cfg.prop) {
                out.generation = HeaderGeneration::C;
                out.version = kVersionGenCGrounding;
                out.raw58 = 0x40000000u; // grounding sections present
                simulate_gen_c_sections(p, out.gen_c);
            }
            break;
        }
        out.with_disp = cfg.with_disp;
        out.with_ref = cfg.with_ref;
        out.data_count = uint16_t(out.layout().value_count(kBoneCount));
        out.avatar_index = uint32_t(avatar);
        out.avatar_name.assign(names[size_t(avatar)]);
        out.frame_index = out.kind == FrameKind::BvhString ? 0 : cfg.first_frame_index + uint32_t(t);
        // The reference node stays at zero (values are zeroed above).
        const BvhLayout layout = out.layout();
        for (int b = 0; b < kBoneCount; ++b) {
            if (layout.has_position(b)) {
                const glm::vec3& o = p.offset[size_t(b)];
                float* v = out.values.data() + layout.offset(b);
                v[0] = o.x;
                v[1] = o.y;
                v[2] = o.z;
            }
            const glm::vec3 e = quat_to_euler(p.rotation[size_t(b)], cfg.rotation_order);
            float* v = out.values.data() + layout.rotation_offset(b);
            v[0] = e.x;
            v[1] = e.y;
            v[2] = e.z;
        }
    }

    // docs/protocol.md §4.2: global positions (m) and velocities of each part's joint, the
    // sensor's gravity-free acceleration and angular velocity in the sensor's frame, and lost = 1
    // for the parts a suit has no sensor on. Derivatives are backward differences over the
    // simulator's own steps, so integrating velocity and gyro reproduces the stream's motion.
    void fill_calc_legacy(int avatar, uint64_t t, LegacyCalcFrame& out) const;
    void fill_calc(int avatar, uint64_t t, CalcFrame& out) const {
        const BoneTable& table = bone_table(skeleton);
        SkeletonPose p[3];
        std::array<glm::quat, kBoneCount> rot[3];
        std::array<glm::vec3, kBoneCount> pos[3];
        // Velocity and acceleration from the two previous steps (finite differences).
        for (int i = 0; i < 3; ++i) {
            pose(avatar, (double(t) - i) * period, p[i]);
            p[i].global(table, rot[i], pos[i]);
        }
        out = CalcFrame{};
        out.version = kCalcVersion;
        out.avatar_index = uint32_t(avatar);
        out.avatar_name.assign(names[size_t(avatar)]);
        out.frame_index = cfg.first_frame_index + uint32_t(t);
        out.category = 1;
        out.mask = 0xFE;
        out.body_count = kBoneCount;
        out.data_size = uint32_t(calc_block_size(1, 0xFE) * kBoneCount);
        const float dt = float(period);
        for (int b = 0; b < kBoneCount; ++b) {
            CalcBodyPart& part = out.parts[size_t(b)];
            const glm::quat& q = rot[0][size_t(b)];
            part.bone_quat = glm::vec4(q.x, q.y, q.z, q.w);
            part.sensor_quat = part.bone_quat;
            // Calc positions are metres; joint position is where the part meets its parent.
            glm::vec3 x0 = pos[0][size_t(b)] * 0.01f, x1 = pos[1][size_t(b)] * 0.01f,
                      x2 = pos[2][size_t(b)] * 0.01f;
            glm::vec3 v0 = (x0 - x1) / dt, v1 = (x1 - x2) / dt;
            part.position = x0;
            part.velocity = v0;
            // Axis Studio removes gravity: a part at rest reads 0.
            part.accel = glm::inverse(q) * ((v0 - v1) / dt);
            glm::quat dq = glm::inverse(rot[1][size_t(b)]) * q;
            if (dq.w < 0) {
                dq = -dq;
            }
            float angle = 2.0f * std::acos(std::min(1.0f, dq.w));
            glm::vec3 ax(dq.x, dq.y, dq.z);
            float len = glm::length(ax);
            part.gyro = len > 1e-7f ? ax / len * (angle / dt) : glm::vec3(0);
            part.lost = has_body_sensor(b) ? 0 : 1;
        }
    }
};

void Simulator::Impl::fill_calc_legacy(int avatar, uint64_t t, LegacyCalcFrame& out) const {
    // The same quantities as Axis Studio's Calc, in Axis Neuron's frame (docs/protocol.md §4.1):
    // 16 floats per bone in its own body order (§5.3), quaternions w first, then the two foot
    // contact flags (1 = on the floor).
    fill_calc(avatar, t, calc);
    out = LegacyCalcFrame{};
    out.version = kVersionAxisNeuron;
    out.avatar_index = calc.avatar_index;
    out.avatar_name = calc.avatar_name;
    out.frame_index = calc.frame_index;
    out.bone_count = kBoneCount;
    for (int i = 0; i < kBoneCount; ++i) {
        const CalcBodyPart& part = calc.parts[size_t(legacy_calc_to_bvh_index(i))];
        LegacyCalcBone& bone = out.bones[size_t(i)];
        bone.position = part.position;
        bone.velocity = part.velocity;
        bone.quat_wxyz = glm::vec4(part.bone_quat.w, part.bone_quat.x, part.bone_quat.y, part.bone_quat.z);
        bone.accel = part.accel;
        bone.gyro = part.gyro;
    }
    SkeletonPose p;
    pose(avatar, double(t) * period, p);
    std::array<glm::quat, kBoneCount> rot;
    std::array<glm::vec3, kBoneCount> pos;
    p.global(bone_table(skeleton), rot, pos);
    out.extra_count = 2;
    for (int side = 0; side < 2; ++side) {
        const size_t foot = size_t(side == 0 ? 6 : 3); // left foot first
        const float lowest = std::min(toe_point(rot[foot], pos[foot]).y, heel_point(rot[foot], pos[foot]).y);
        out.extra[size_t(side)] = lowest < 2.0f ? 1.0f : 0.0f;
    }
    out.data_count = uint32_t(16 * kBoneCount + out.extra_count);
}

Simulator::Simulator() : impl_(new Impl) {}
Simulator::~Simulator() = default;

const SimulatorConfig& Simulator::config() const {
    return impl_->cfg;
}
uint64_t Simulator::tick() const {
    return impl_->tick;
}
SkeletonKind Simulator::skeleton() const {
    return impl_->skeleton;
}
const CaptureSourceStats& Simulator::capture_stats() const {
    return impl_->capture.stats();
}

std::string Simulator::avatar_name(int avatar) const {
    return avatar >= 0 && size_t(avatar) < impl_->names.size() ? impl_->names[size_t(avatar)] : std::string();
}

bool Simulator::open(const SimulatorConfig& config, std::string* error) {
    Impl& d = *impl_;
    d.cfg = config;
    d.tick = 0;
    if (config.rate_hz < kMinSimRateHz || config.rate_hz > kMaxSimRateHz) {
        if (error) {
            *error = "simulator rate must be between " + std::to_string(kMinSimRateHz) + " and " +
                     std::to_string(kMaxSimRateHz) + " Hz";
        }
        return false;
    }
    if (config.avatar_count < 1 || config.avatar_count > kMaxSimAvatars) {
        if (error) {
            *error = "simulator avatar count must be between 1 and " + std::to_string(kMaxSimAvatars);
        }
        return false;
    }
    d.period = 1.0 / config.rate_hz;
    d.root_shift.assign(size_t(config.avatar_count), glm::vec3(0));
    d.skeleton = SkeletonKind::AxisStudio;
    d.names.clear();
    for (int a = 0; a < config.avatar_count; ++a) {
        if (size_t(a) < config.avatar_names.size() && !config.avatar_names[size_t(a)].empty()) {
            d.names.push_back(config.avatar_names[size_t(a)]);
        } else {
            char name[16];
            std::snprintf(name, sizeof name, "chr%02d", a);
            d.names.push_back(name);
        }
    }
    switch (config.source) {
    case SimSource::Procedural:
        break;
    case SimSource::BvhFile: {
        if (!read_bvh_file(config.path, d.file, error)) {
            return false;
        }
        int first = 0;
        std::vector<int> first_channel(d.file.joints.size());
        for (size_t j = 0; j < d.file.joints.size(); ++j) {
            first_channel[j] = first;
            first += int(d.file.joints[j].channels.size());
        }
        int found = 0;
        // The two skeletons share names at different indices (Neck is 10 in Axis Studio, 11 in
        // Axis Neuron), so pick the file's skeleton first and match names within it.
        const SkeletonKind kind =
            d.file.find_joint("Spine3") >= 0 ? SkeletonKind::AxisNeuron : SkeletonKind::AxisStudio;
        d.skeleton = kind;
        const SkeletonKind other =
            kind == SkeletonKind::AxisNeuron ? SkeletonKind::AxisStudio : SkeletonKind::AxisNeuron;
        for (int b = 0; b < kBoneCount; ++b) {
            int j = d.file.find_joint(bone_table(kind).names[size_t(b)]);
            if (j < 0 && find_bone(kind, bone_table(other).names[size_t(b)]) < 0) {
                j = d.file.find_joint(bone_table(other).names[size_t(b)]);
            }
            d.file_joint[size_t(b)] = j;
            d.file_order[size_t(b)] = kDefaultRotationOrder;
            d.file_first_channel[size_t(b)] = j >= 0 ? first_channel[size_t(j)] : 0;
            if (j >= 0) {
                ++found;
                rotation_channel_order(d.file.joints[size_t(j)].channels, d.file_order[size_t(b)]);
            }
        }
        if (found == 0 || d.file_joint[0] < 0) {
            if (error) {
                *error = "'" + config.path + "' has no Axis skeleton (no Hips)";
            }
            return false;
        }
        break;
    }
    case SimSource::Capture: {
        if (!(config.capture_speed > 0) || config.capture_speed > 1e300) {
            if (error) {
                *error = "the capture speed must be positive";
            }
            return false;
        }
        if (!d.capture.open(config.path, error, CaptureInput::RegularFile)) {
            return false;
        }
        if (!d.capture.is_capture()) {
            d.capture.close();
            if (error) {
                *error = "'" + config.path + "' is not a capture file";
            }
            return false;
        }
        CapturePlayback playback;
        playback.speed = config.capture_speed;
        playback.fast = config.capture_fast;
        playback.loop = config.loop;
        playback.loop_gap_ns = int64_t(d.period * 1e9);
        d.capture.set_playback(playback);
        break;
    }
    }
    return true;
}

bool Simulator::next(SimBatch& out) {
    Impl& d = *impl_;
    out.bytes.clear();
    out.packets.clear();
    out.source_ipv4 = 0;
    out.source_port = 0;
    if (d.cfg.source == SimSource::Capture) {
        if (!d.capture.next(d.piece)) {
            return false;
        }
        out.due_ns = d.piece.due_ns;
        out.bytes.swap(d.piece.bytes);
        plan_datagrams(d.piece.frames, out.bytes.size(), out.packets);
        out.source_ipv4 = d.piece.source_ipv4;
        out.source_port = d.piece.source_port;
        ++d.tick;
        return true;
    }
    if (d.cfg.source == SimSource::BvhFile && !d.cfg.loop && d.file.frame_time > 0 &&
        double(d.tick) * d.period >= d.file.frame_time * d.file.frame_count) {
        return false;
    }
    out.due_ns = int64_t(double(d.tick) * d.period * 1e9);
    for (int a = 0; a < d.cfg.avatar_count; ++a) {
        uint32_t begin = uint32_t(out.bytes.size());
        if (d.cfg.kind != SimPacketKind::Calc) {
            d.fill_bvh(a, d.tick, d.bvh);
            if (d.cfg.kind == SimPacketKind::String) {
                encode_bvh_string(d.bvh, out.bytes, true);
            } else {
                encode_bvh(d.bvh, out.bytes);
            }
            out.packets.push_back({begin, uint32_t(out.bytes.size()) - begin});
            begin = uint32_t(out.bytes.size());
        }
        if (d.cfg.kind == SimPacketKind::Calc || d.cfg.with_calc) {
            if (d.skeleton == SkeletonKind::AxisNeuron) {
                d.fill_calc_legacy(a, d.tick, d.legacy);
                encode_calc_legacy(d.legacy, out.bytes);
            } else {
                d.fill_calc(a, d.tick, d.calc);
                encode_calc(d.calc, out.bytes);
            }
            out.packets.push_back({begin, uint32_t(out.bytes.size()) - begin});
        }
    }
    ++d.tick;
    return true;
}

void Simulator::zero_position(const std::string& name) {
    Impl& d = *impl_;
    for (int a = 0; a < d.cfg.avatar_count; ++a) {
        if (!name.empty() && d.names[size_t(a)] != name) {
            continue;
        }
        SkeletonPose p;
        d.raw_pose(a, double(d.tick) * d.period, p);
        d.root_shift[size_t(a)] = glm::vec3(-p.offset[0].x, 0, -p.offset[0].z);
    }
}

void Simulator::bvh_frame(int avatar, uint64_t tick, BvhFrame& out) const {
    impl_->fill_bvh(avatar, tick, out);
}
void Simulator::calc_frame(int avatar, uint64_t tick, CalcFrame& out) const {
    impl_->fill_calc(avatar, tick, out);
}
void Simulator::legacy_calc_frame(int avatar, uint64_t tick, LegacyCalcFrame& out) const {
    impl_->fill_calc_legacy(avatar, tick, out);
}

} // namespace axis
