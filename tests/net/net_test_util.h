// Helpers shared by the loopback tests: bounded waiting, and comparing received frames with
// what the simulator sent.
#pragma once

#include "core/net/receiver.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/encoder.h"
#include "core/sim/sim_server.h"
#include "core/sim/simulator.h"

#include <chrono>
#include <doctest/doctest.h>
#include <thread>

namespace axis::test {

// Polls `pred` every millisecond until it holds or timeout_ms passed. Returns pred().
template <class Pred> bool wait_until(Pred&& pred, int timeout_ms) {
    auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!pred()) {
        if (std::chrono::steady_clock::now() >= until) {
            return pred();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
}

inline double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

inline bool same_bvh(const BvhFrame& a, const BvhFrame& b, std::string* why) {
    auto fail = [&](const char* what) {
        if (why) {
            *why = what;
        }
        return false;
    };
    if (a.kind != b.kind) {
        return fail("kind");
    }
    if (a.avatar_index != b.avatar_index || !(a.avatar_name == b.avatar_name)) {
        return fail("avatar");
    }
    if (a.kind == FrameKind::Bvh && (a.frame_index != b.frame_index || a.version != b.version)) {
        return fail("frame_index/version");
    }
    if (a.data_count != b.data_count || a.with_disp != b.with_disp || a.with_ref != b.with_ref) {
        return fail("layout");
    }
    for (int i = 0; i < a.data_count; ++i) {
        if (a.values[size_t(i)] != b.values[size_t(i)]) {
            return fail("value");
        }
    }
    return true;
}

inline bool same_calc(const CalcFrame& a, const CalcFrame& b, std::string* why) {
    auto fail = [&](const char* what) {
        if (why) {
            *why = what;
        }
        return false;
    };
    if (a.avatar_index != b.avatar_index || !(a.avatar_name == b.avatar_name) ||
        a.frame_index != b.frame_index) {
        return fail("header");
    }
    if (a.category != b.category || a.mask != b.mask || a.body_count != b.body_count) {
        return fail("layout");
    }
    for (int i = 0; i < a.body_count; ++i) {
        const CalcBodyPart &p = a.parts[size_t(i)], &q = b.parts[size_t(i)];
        if (p.sensor_quat != q.sensor_quat || p.gyro != q.gyro || p.accel != q.accel ||
            p.velocity != q.velocity || p.position != q.position || p.bone_quat != q.bone_quat ||
            p.lost != q.lost) {
            return fail("body part");
        }
    }
    return true;
}

// A UDP receiver on 127.0.0.1, any free port, keeping every frame in its record queue.
inline ReceiverConfig udp_loopback_config() {
    ReceiverConfig rc;
    rc.transport = Transport::Udp;
    rc.host = "127.0.0.1";
    rc.port = 0;
    rc.enable_record_queue = true;
    return rc;
}

// `server` serving `sc` on a free loopback TCP port and `rx` connected to it, keeping every frame
// in its record queue.
inline bool start_tcp_pair(SimServerConfig sc, SimServer& server, Receiver& rx, std::string& error) {
    sc.tcp_port = 0;
    if (!server.start(sc, &error)) {
        return false;
    }
    ReceiverConfig rc;
    rc.port = server.tcp_port();
    rc.enable_record_queue = true;
    return rx.start(rc, &error);
}

// A binary BVH frame (Axis Studio skeleton, displacement) whose values are first_value + i.
inline std::vector<uint8_t> bvh_bytes(uint32_t avatar, uint32_t frame_index, const std::string& name,
                                      float first_value = 1.5f) {
    BvhFrame f;
    f.generation = HeaderGeneration::B;
    f.version = kVersionAxisStudio;
    f.with_disp = true;
    f.data_count = uint16_t(bvh_value_count(kBoneCount, true, false));
    f.avatar_index = avatar;
    f.avatar_name.assign(name);
    f.frame_index = frame_index;
    for (int i = 0; i < f.data_count; ++i) {
        f.values[size_t(i)] = first_value + float(i);
    }
    std::vector<uint8_t> out;
    encode_bvh(f, out);
    return out;
}

// An Axis Studio Calc frame (category 1, mask 0xFE, 59 parts) whose values are all zero but the
// Hips position, which holds frame_index so that frames differ.
inline std::vector<uint8_t> calc_bytes(uint32_t avatar, uint32_t frame_index, const std::string& name) {
    CalcFrame f;
    f.version = kVersionGenC;
    f.avatar_index = avatar;
    f.avatar_name.assign(name);
    f.frame_index = frame_index;
    f.category = 1;
    f.mask = 0xFE;
    f.body_count = kBoneCount;
    f.data_size = uint32_t(calc_block_size(1, 0xFE) * kBoneCount);
    f.parts[0].position = glm::vec3(float(frame_index), 0.0f, 0.0f);
    std::vector<uint8_t> out;
    encode_calc(f, out);
    return out;
}

} // namespace axis::test
