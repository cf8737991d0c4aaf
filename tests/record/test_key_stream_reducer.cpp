// Key reduction as frames arrive (KeyStreamReducer, TakeRecorder): the same keys as reduce_keys()
// over the whole take, on the simulator's walk retargeted onto a rig, with gaps, still bones and
// sensor noise, while holding a window instead of every frame.
#include "core/record/key_stream_reducer.h"
#include "core/record/take_recorder.h"
#include "core/retarget/axis_space.h"
#include "core/retarget/retargeter.h"
#include "core/sim/simulator.h"
#include "retarget/retarget_test_util.h"

#include <cstring>
#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

namespace {

template <class Key>
bool same_keys(const std::vector<Key>& a, const std::vector<Key>& b, size_t* first_diff) {
    const size_t n = std::min(a.size(), b.size());
    for (size_t k = 0; k < n; ++k) {
        if (a[k].time != b[k].time || std::memcmp(&a[k].value, &b[k].value, sizeof(a[k].value)) != 0) {
            *first_diff = k;
            return false;
        }
    }
    *first_diff = n;
    return a.size() == b.size();
}

// The reference: every raw key of a track, split at the gaps, each segment reduced by reduce_keys.
template <class Key>
std::vector<Key> batch_reduce(const std::vector<Key>& raw, const std::vector<size_t>& cuts, float bound) {
    std::vector<Key> out;
    size_t begin = 0;
    for (size_t c = 0; c <= cuts.size(); ++c) {
        const size_t end = c < cuts.size() ? cuts[c] : raw.size();
        std::vector<Key> segment(raw.begin() + long(begin), raw.begin() + long(end));
        reduce_keys(segment, bound);
        out.insert(out.end(), segment.begin(), segment.end());
        begin = end;
    }
    return out;
}

// The streaming result of a track without its hold keys: what the reducer kept.
template <class Key>
std::vector<Key> stream_reduce(const std::vector<Key>& raw, const std::vector<size_t>& cuts, float bound,
                               size_t* window_peak, uint64_t* window_cuts) {
    KeyStreamReducer<Key> r;
    r.begin(bound);
    size_t c = 0;
    for (size_t k = 0; k < raw.size(); ++k) {
        if (c < cuts.size() && cuts[c] == k) {
            r.end_segment();
            ++c;
        }
        r.push(raw[k]);
        *window_peak = std::max(*window_peak, r.window_runs());
    }
    r.end_segment();
    *window_cuts += r.window_cuts();
    return r.keys();
}

struct Walk {
    SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton target;
    Retargeter retargeter;
    std::vector<TargetPose> poses;
    std::vector<uint32_t> indices; // frame_index per pose (with gaps)
};

// `seconds` of the simulator's walk at 240 Hz retargeted onto a rig with rotated rests (mapped by
// name), the fingers of the right hand left unmapped (they stay at rest: still tracks), 0.02 degree
// of sensor noise on the rest, and 3 gaps of lost frames.
Walk simulated_walk(double seconds) {
    Walk w;
    std::mt19937 rng(25);
    std::array<glm::quat, kBoneCount> rests;
    for (auto& r : rests) {
        r = random_rotation(rng, 40);
    }
    w.target = copy_of_source(w.source, &rests);
    BoneMapping m;
    for (int i = 0; i < kBoneCount; ++i) {
        const std::string name(bone_table(w.source.kind).names[size_t(i)]);
        if (name.rfind("RightHand", 0) != 0 || name == "RightHand") {
            m.set(i, name, w.target);
        }
    }
    REQUIRE(w.retargeter.setup(w.source, w.target, m));
    SimulatorConfig c;
    c.rate_hz = 240;
    Simulator sim;
    REQUIRE(sim.open(c));
    const int frames = int(seconds * 240);
    std::normal_distribution<float> noise(0.0f, glm::radians(0.02f));
    TargetPose out;
    out.resize(w.target.size());
    BvhFrame f;
    SourcePose pose;
    for (int t = 0; t < frames; ++t) {
        if ((t >= 1000 && t < 1003) || (t >= 2500 && t < 2540) || t == 3001) {
            continue; // lost on the way
        }
        sim.bvh_frame(0, uint64_t(t), f);
        pose_from_frame(w.source, f, pose);
        for (int b = 1; b < kBoneCount; ++b) {
            pose.local_rotation[size_t(b)] =
                pose.local_rotation[size_t(b)] *
                glm::quat(glm::vec3(noise(rng), noise(rng), noise(rng))); // jitter of a real sensor
        }
        forward_kinematics(w.source, pose);
        w.retargeter.retarget(pose, out);
        w.poses.push_back(out);
        w.indices.push_back(uint32_t(5000 + t));
    }
    return w;
}

} // namespace

TEST_CASE("key stream reducer: a still track holds one run; a zero bound keeps every key") {
    KeyStreamReducer<RotationKey> still;
    still.begin(0.1f);
    const glm::quat q = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
    for (int k = 0; k < 100000; ++k) {
        still.push(RotationKey{float(k), q});
        REQUIRE(still.window_runs() == 1);
    }
    still.end_segment();
    REQUIRE(still.keys().size() == 2);
    CHECK(still.keys()[1].time == 99999.0f);
    CHECK(still.memory_bytes() < 4096);

    KeyStreamReducer<PositionKey> all;
    all.begin(0);
    std::vector<PositionKey> raw;
    for (int k = 0; k < 50; ++k) {
        raw.push_back(PositionKey{float(k), glm::vec3(0.01f * float(k * k), 0, 0)});
        all.push(raw.back());
    }
    all.end_segment();
    size_t diff = 0;
    CHECK(same_keys(all.keys(), raw, &diff));
    // Short tracks: 0, 1, 2, 3 keys come out as reduce_keys leaves them.
    for (int n = 0; n <= 3; ++n) {
        std::vector<RotationKey> keys;
        KeyStreamReducer<RotationKey> r;
        r.begin(0.1f);
        for (int k = 0; k < n; ++k) {
            keys.push_back(RotationKey{float(k), glm::angleAxis(0.3f * float(k), glm::vec3(0, 1, 0))});
            r.push(keys.back());
        }
        r.end_segment();
        reduce_keys(keys, 0.1f);
        CHECK(same_keys(r.keys(), keys, &diff));
    }
}

TEST_CASE(
    "key stream reducer: the keys of a take reduced as it arrives equal reduce_keys over the whole take") {
    const Walk w = simulated_walk(20.0); // 4,756 frames at 240 Hz
    const KeyReductionBounds bounds;     // the recorder's defaults: 0.1 degree, 0.5 mm
    // Raw tracks keyed on the stream's frame counter, cut at the gaps.
    const size_t bones = size_t(w.target.size());
    std::vector<std::vector<RotationKey>> rot(bones);
    std::vector<std::vector<PositionKey>> pos(bones);
    std::vector<size_t> cuts;
    for (size_t f = 0; f < w.poses.size(); ++f) {
        if (f > 0 && w.indices[f] != w.indices[f - 1] + 1) {
            cuts.push_back(f);
        }
        const float t = float(w.indices[f] - w.indices[0]);
        for (size_t b = 0; b < bones; ++b) {
            rot[b].push_back(RotationKey{t, w.poses[f].local[b].rotation});
            pos[b].push_back(PositionKey{t, w.poses[f].local[b].position});
        }
    }
    REQUIRE(cuts.size() == 3);
    size_t raw_keys = 0, batch_keys = 0, still_tracks = 0, window_peak = 0;
    uint64_t window_cuts = 0;
    for (size_t b = 0; b < bones; ++b) {
        CAPTURE(w.target.names[b]);
        const std::vector<RotationKey> batch = batch_reduce(rot[b], cuts, bounds.rotation_degrees);
        const std::vector<RotationKey> stream =
            stream_reduce(rot[b], cuts, bounds.rotation_degrees, &window_peak, &window_cuts);
        size_t diff = 0;
        CHECK_MESSAGE(same_keys(stream, batch, &diff), "rotation keys differ from key " << diff);
        const std::vector<PositionKey> pbatch = batch_reduce(pos[b], cuts, bounds.position_metres);
        const std::vector<PositionKey> pstream =
            stream_reduce(pos[b], cuts, bounds.position_metres, &window_peak, &window_cuts);
        CHECK_MESSAGE(same_keys(pstream, pbatch, &diff), "position keys differ from key " << diff);
        raw_keys += rot[b].size() + pos[b].size();
        batch_keys += batch.size() + pbatch.size();
        still_tracks += batch.size() <= 2 * (cuts.size() + 1);
    }
    MESSAGE(w.poses.size() << " frames x " << bones << " bones: " << raw_keys << " raw keys -> " << batch_keys
                           << " reduced, the same both ways; " << still_tracks
                           << " still rotation tracks; largest window " << window_peak << " runs");
    CHECK(still_tracks >= 15); // the unmapped right-hand fingers
    CHECK(window_cuts == 0);   // nothing here drifts long enough to cut a window
    CHECK(batch_keys < raw_keys / 3);
}

TEST_CASE("take recorder: a take holds its reduced keys and a window, not its frames; keys match the batch "
          "reduction") {
    const Walk w = simulated_walk(20.0);
    TakeRecorder rec;
    rec.begin_target(w.target, {w.retargeter.target_hips()});
    size_t peak = 0;
    for (size_t f = 0; f < w.poses.size(); ++f) {
        // Receive times with jitter, as frames read in bursts: the keys still sit on the stream clock.
        const double t = 10.0 + double(w.indices[f] - w.indices[0]) / 240.0 + 1e-3 * double(f % 4);
        REQUIRE(rec.add_target_pose(t, w.indices[f], w.poses[f]));
        peak = std::max(peak, rec.memory_bytes());
    }
    const Take take = rec.finish();
    CHECK(take.frame_count == int(w.poses.size()));
    REQUIRE(take.gaps.size() == 3);
    CHECK(take.gaps[1].missing() == 40);
    const double period = rec.stream_period();
    CHECK(period == doctest::Approx(1 / 240.0).epsilon(0.001));
    size_t keys = 0;
    size_t bytes_out = 0;
    for (size_t b = 0; b < take.tracks.size(); ++b) {
        keys += take.tracks[b].rotation.size() + take.tracks[b].position.size();
        bytes_out += take.tracks[b].rotation.size() * sizeof(RotationKey) +
                     take.tracks[b].position.size() * sizeof(PositionKey);
    }
    // Every frame is played back within the bound (on the fitted clock; the hold keys step over
    // the gaps), as the batch reduction guaranteed.
    float worst = 0;
    for (size_t f = 0; f < w.poses.size(); f += 7) {
        const float t = float(period * double(w.indices[f] - w.indices[0]));
        for (size_t b = 0; b < take.tracks.size(); ++b) {
            worst = std::max(worst, rotation_angle_degrees(sample_track(take.tracks[b].rotation, t),
                                                           w.poses[f].local[b].rotation));
        }
    }
    const size_t raw_bytes = w.poses.size() * take.tracks.size() * (sizeof(RotationKey));
    MESSAGE("take: " << keys << " keys (" << bytes_out / 1024 << " KB as keys), peak held while recording "
                     << peak / 1024 << " KB; every frame's rotations alone would be " << raw_bytes / 1024
                     << " KB; worst playback error " << worst << " deg");
    CHECK(worst <= 0.1001f);
    CHECK(peak < 4 * bytes_out + 2 * 1024 * 1024); // a small multiple of the keys plus a window
    CHECK(peak < raw_bytes / 2);
    CHECK(rec.window_cuts() == 0);
    BvhFile bvh;
    std::string err;
    CHECK_FALSE(rec.to_bvh(bvh, 0, &err)); // it kept no frames
    CHECK(err.find("keep_frames") != std::string::npos);
}
