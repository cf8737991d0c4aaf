// Retargeting on the writer thread (live/rig_table.h): the pose a rig gets is the retarget of that
// very frame by that very job, jobs never mix, and the table is bounded. Driven through a
// FramePipeline (its PoseHub runs the rigs) with real encoded frames, and through a Receiver on real loopback
// UDP while the consumer swaps jobs (run under TSan by tests/run_all.sh).
#include "core/live/pose_hub.h"
#include "core/live/rig_table.h"
#include "core/net/frame_pipeline.h"
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/retarget/auto_map.h"
#include "net/net_test_util.h"
#include "retarget/retarget_test_util.h"

#include <atomic>
#include <doctest/doctest.h>
#include <map>
#include <memory>
#include <thread>
#include <vector>

using namespace axis;
using axis::test::bvh_bytes;
using axis::test::copy_of_source;
using axis::test::rig_with_root;
using axis::test::same_local;
using axis::test::wait_until;

namespace {

constexpr int64_t kMs = 1000000;

std::shared_ptr<RigJob> make_job(const SourceSkeleton& s, const TargetSkeleton& t, uint32_t avatar,
                                 UndrivenBones undriven = UndrivenBones::Reference) {
    auto job = std::make_shared<RigJob>();
    job->avatar = avatar;
    REQUIRE(job->retargeter.setup(s, t, auto_map(s.kind, t).mapping));
    job->undriven = undriven;
    return job;
}

// The frame a pipeline fed last, decoded and retargeted on this thread: what the rig must show.
TargetPose expected(const FramePipeline& p, uint32_t avatar, const SourceSkeleton& s, const RigJob& job,
                    const TargetPose* given = nullptr) {
    BvhFrame latest;
    REQUIRE(p.latest_bvh(avatar, latest, nullptr));
    auto pose = std::make_unique<SourcePose>();
    pose_from_frame(s, latest, *pose);
    TargetPose out;
    out.resize(job.retargeter.bone_count());
    if (given) {
        out.local = given->local;
    }
    job.retargeter.retarget(*pose, out, job.undriven);
    return out;
}

struct Fixture {
    SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::YXZ);
    std::shared_ptr<RigTable> rigs = std::make_shared<RigTable>();
    std::shared_ptr<PoseHub> hub = std::make_shared<PoseHub>(skeleton, rigs);
    FramePipeline pipeline;
    Framer framer;
    int64_t now = 0;

    Fixture() {
        PipelineOptions o;
        o.observer = hub;
        pipeline.reset(o);
    }
    void send(uint32_t avatar, uint32_t frame_index, float first_value = 1.5f) {
        auto bytes = bvh_bytes(avatar, frame_index, "p" + std::to_string(avatar), first_value);
        now += 8 * kMs;
        pipeline.feed(framer, bytes.data(), bytes.size(), now);
    }
    // A rig whose job (avatar 0) retargeted a first frame, which the consumer took.
    int posed_rig() {
        const int rig = rigs->open();
        rigs->set_job(rig, make_job(skeleton, copy_of_source(skeleton), 0), now);
        send(0, 1);
        REQUIRE(rigs->latest(rig, now) != nullptr);
        return rig;
    }
    // Frames of avatar 0 from `index` on, for `span_ns` past now with no pose taken; returns the
    // index of the next frame.
    uint32_t send_for(int64_t span_ns, uint32_t index) {
        const int64_t from = now;
        while (now - from <= span_ns) {
            send(0, index++);
        }
        return index;
    }
};

} // namespace

TEST_CASE(
    "rig table: the writer retargets each frame of the job's avatar, bit for bit the consumer's retarget") {
    Fixture f;
    const TargetSkeleton target = copy_of_source(f.skeleton);
    const int rig = f.rigs->open();
    REQUIRE(rig >= 0);
    CHECK(f.rigs->latest(rig, f.now) == nullptr); // no job yet
    auto job = make_job(f.skeleton, target, 3);
    const uint64_t id = f.rigs->set_job(rig, job, f.now);
    CHECK(id != 0);
    CHECK(f.rigs->latest(rig, f.now) == nullptr); // no frame yet
    for (uint32_t i = 1; i <= 5; ++i) {
        f.send(3, 100 + i, 0.5f * float(i));
        const RigPose* pose = f.rigs->latest(rig, f.now);
        REQUIRE(pose != nullptr);
        CHECK(pose->job_id == id);
        CHECK(pose->frame_index == 100 + i);
        CHECK(pose->sequence == i);
        CHECK(pose->receive_ns == f.now);
        CHECK(same_local(pose->pose, expected(f.pipeline, 3, f.skeleton, *job)));
    }
    CHECK(f.rigs->runs() == 5);
    // Another avatar's frames are not its own.
    f.send(4, 1);
    CHECK(f.rigs->runs() == 5);
    CHECK(f.rigs->latest(rig, f.now)->frame_index == 105); // the newest it made stays
}

TEST_CASE("rig table: a new job's rig never shows the old job's pose; close stops the work") {
    Fixture f;
    const TargetSkeleton target = copy_of_source(f.skeleton);
    const int rig = f.rigs->open();
    auto plain = make_job(f.skeleton, target, 0);
    f.rigs->set_job(rig, plain, f.now);
    f.send(0, 1);
    REQUIRE(f.rigs->latest(rig, f.now) != nullptr);
    auto mirrored = make_job(f.skeleton, target, 0);
    RetargetSettings settings;
    settings.mirror = true;
    mirrored->retargeter.set_settings(settings);
    const uint64_t second = f.rigs->set_job(rig, mirrored, f.now);
    CHECK(f.rigs->latest(rig, f.now) == nullptr); // the frame it has was made by the first job
    f.send(0, 2);
    const RigPose* pose = f.rigs->latest(rig, f.now);
    REQUIRE(pose != nullptr);
    CHECK(pose->job_id == second);
    CHECK(same_local(pose->pose, expected(f.pipeline, 0, f.skeleton, *mirrored)));
    CHECK_FALSE(same_local(pose->pose, expected(f.pipeline, 0, f.skeleton, *plain)));
    // No job: no work. Closed: no work, and the next owner of the rig starts empty.
    f.rigs->set_job(rig, nullptr, f.now);
    const uint64_t runs = f.rigs->runs();
    f.send(0, 3);
    CHECK(f.rigs->runs() == runs);
    CHECK(f.rigs->latest(rig, f.now) == nullptr);
    f.rigs->set_job(rig, plain, f.now);
    f.rigs->close(rig);
    f.send(0, 4);
    CHECK(f.rigs->runs() == runs);
    const int again = f.rigs->open();
    CHECK(again == rig);
    CHECK(f.rigs->latest(again, f.now) == nullptr);
}

TEST_CASE("rig table: four rigs on one avatar are each retargeted once per frame, from one decode") {
    Fixture f;
    const TargetSkeleton target = copy_of_source(f.skeleton);
    std::vector<int> rigs;
    for (int i = 0; i < 4; ++i) {
        rigs.push_back(f.rigs->open());
        f.rigs->set_job(rigs.back(), make_job(f.skeleton, target, 1), f.now);
    }
    CHECK(rigs == std::vector<int>{0, 1, 2, 3});
    for (uint32_t i = 1; i <= 10; ++i) {
        f.send(1, i);
    }
    CHECK(f.rigs->runs() == 40);
    for (int rig : rigs) {
        REQUIRE(f.rigs->latest(rig, f.now) != nullptr);
        CHECK(f.rigs->latest(rig, f.now)->frame_index == 10);
    }
}

TEST_CASE("rig table: Given mode starts from the job's rig pose (a rotated Root above the Hips)") {
    Fixture f;
    const TargetSkeleton target = rig_with_root(f.skeleton);
    auto job = make_job(f.skeleton, target, 0, UndrivenBones::Given);
    REQUIRE(job->retargeter.reads_given(UndrivenBones::Given));
    CHECK_FALSE(job->retargeter.reads_given(UndrivenBones::Reference));
    job->given = axis::test::rest_pose(target);
    job->given.local[0].rotation = glm::angleAxis(glm::radians(40.0f), glm::vec3(0, 1, 0));
    job->given.local[0].position = glm::vec3(0.5f, 0, -1);
    const int rig = f.rigs->open();
    f.rigs->set_job(rig, job, f.now);
    // Three frames: each of the three buffers starts from the given pose once.
    for (uint32_t i = 1; i <= 4; ++i) {
        f.send(0, i, float(i));
        const RigPose* pose = f.rigs->latest(rig, f.now);
        REQUIRE(pose != nullptr);
        const TargetPose want = expected(f.pipeline, 0, f.skeleton, *job, &job->given);
        CHECK(same_local(pose->pose, want));
        // The Hips are placed under the turned Root: their world rotation includes its 40 degrees.
        const int hips = job->retargeter.target_hips();
        CHECK(pose->pose.global[size_t(hips)].rotation == want.global[size_t(hips)].rotation);
    }
    // Root motion: the Root is driven and its scale still comes from the given pose.
    auto rooted = make_job(f.skeleton, target, 0, UndrivenBones::Given);
    RetargetSettings root_motion;
    root_motion.root_motion = true;
    rooted->retargeter.set_settings(root_motion);
    REQUIRE(rooted->retargeter.drives_position(0));
    rooted->given = job->given;
    rooted->given.local[0].scale = glm::vec3(1.5f);
    f.rigs->set_job(rig, rooted, f.now);
    for (uint32_t i = 5; i <= 9; ++i) {
        f.send(0, i, float(i));
        const RigPose* pose = f.rigs->latest(rig, f.now);
        REQUIRE(pose != nullptr);
        CHECK(same_local(pose->pose, expected(f.pipeline, 0, f.skeleton, *rooted, &rooted->given)));
        CHECK(pose->pose.global[1].scale == glm::vec3(1.5f));
    }
    // With the rest as the given pose the result differs: the given pose is really used.
    auto at_rest = make_job(f.skeleton, target, 0, UndrivenBones::Given);
    at_rest->given = axis::test::rest_pose(target);
    CHECK_FALSE(same_local(expected(f.pipeline, 0, f.skeleton, *at_rest, &at_rest->given),
                           f.rigs->latest(rig, f.now)->pose));
}

TEST_CASE("rig table: the filter runs on every stream frame, at its receive time") {
    Fixture f;
    const TargetSkeleton target = copy_of_source(f.skeleton);
    auto job = make_job(f.skeleton, target, 0);
    job->filter_enabled = true;
    job->filter.min_cutoff = 0.5f;
    job->filter.beta = 0.1f;
    const int rig = f.rigs->open();
    f.rigs->set_job(rig, job, f.now);
    PoseFilter filter;
    filter.rotation = job->filter;
    filter.position = job->filter;
    auto pose = std::make_unique<SourcePose>();
    for (uint32_t i = 1; i <= 6; ++i) {
        f.send(0, i, 0.3f * float(i * i)); // moving, so that filtering changes the result
        BvhFrame latest;
        FrameInfo info;
        REQUIRE(f.pipeline.latest_bvh(0, latest, &info));
        pose_from_frame(f.skeleton, latest, *pose);
        filter.apply(f.skeleton, *pose, double(info.receive_ns) * 1e-9);
        TargetPose want;
        want.resize(target.size());
        job->retargeter.retarget(*pose, want);
        CHECK(same_local(f.rigs->latest(rig, f.now)->pose, want));
        if (i > 1) {
            CHECK_FALSE(
                same_local(f.rigs->latest(rig, f.now)->pose, expected(f.pipeline, 0, f.skeleton, *job)));
        }
    }
}

TEST_CASE("rig table: a rig nobody takes poses of costs the writer nothing, and never shows an old pose") {
    Fixture f;
    const int rig = f.posed_rig();
    // The consumer stops taking (an inactive modifier): after kIdleNs the writer skips the rig.
    f.send_for(RigTable::kIdleNs, 2);
    const uint64_t runs = f.rigs->runs();
    for (uint32_t i = 3; i < 10; ++i) {
        f.send(0, i);
    }
    CHECK(f.rigs->runs() == runs);
    // Back: the newest pose it has is old, so none this time; the next frame is retargeted again.
    CHECK(f.rigs->latest(rig, f.now) == nullptr);
    f.send(0, 10);
    CHECK(f.rigs->runs() == runs + 1);
    const RigPose* pose = f.rigs->latest(rig, f.now);
    REQUIRE(pose != nullptr);
    CHECK(pose->frame_index == 10);
}

TEST_CASE(
    "rig table: back from idle with no frame since, the rig shows no pose from before the skipped ones") {
    Fixture f;
    const int rig = f.posed_rig();
    const uint32_t index = f.send_for(RigTable::kIdleNs + 40 * kMs, 2);
    const uint32_t newest = index - 1;
    // Back (a modifier made active again): the first take is the consumer's own work...
    CHECK(f.rigs->latest(rig, f.now) == nullptr);
    // ... and so is the next one while no frame came since (a render frame between two stream
    // frames): the newest pose the writer made is from before the frames it skipped.
    const RigPose* pose = f.rigs->latest(rig, f.now + kMs);
    if (pose != nullptr) {
        CHECK(pose->frame_index == newest);
    }
    f.send(0, index);
    pose = f.rigs->latest(rig, f.now);
    REQUIRE(pose != nullptr);
    CHECK(pose->frame_index == index);
}

TEST_CASE("rig table: a new receiver session shows no pose of the last one before its first frame") {
    Fixture f;
    const int rig = f.posed_rig();
    // The receiver restarted (AxisMocapReceiver: another host, port or transport) and nothing
    // came yet: the consumer's own path has no frame, so neither has the rig.
    PipelineOptions o;
    o.observer = f.hub; // reset() begins the hub's session, which restarts the rigs' writer state
    f.pipeline.reset(o);
    CHECK(f.rigs->latest(rig, f.now + kMs) == nullptr);
    CHECK(f.rigs->latest(rig, f.now + 2 * kMs) == nullptr);
    f.send(0, 7);
    const RigPose* pose = f.rigs->latest(rig, f.now);
    REQUIRE(pose != nullptr);
    CHECK(pose->frame_index == 7);
    CHECK(pose->sequence == 1); // the new session's first
}

TEST_CASE("rig table: bounded at kCapacity rigs; a closed rig is reused") {
    RigTable table;
    std::vector<int> opened;
    for (int i = 0; i < RigTable::kCapacity; ++i) {
        opened.push_back(table.open());
        CHECK(opened.back() == i);
    }
    CHECK(table.open() == -1);
    table.close(17);
    CHECK(table.open() == 17);
    CHECK(table.open() == -1);
    // Out-of-range rigs are refused, not touched.
    CHECK(table.set_job(-1, std::make_shared<RigJob>(), 0) == 0);
    CHECK(table.set_job(RigTable::kCapacity, std::make_shared<RigJob>(), 0) == 0);
    CHECK(table.latest(RigTable::kCapacity, 0) == nullptr);
    table.close(-3);
}

TEST_CASE("rig table: over loopback UDP, every pose the consumer takes is its job's retarget of that frame") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::YXZ);
    const TargetSkeleton target = copy_of_source(skeleton);
    ReceiverConfig rc = axis::test::udp_loopback_config();
    auto rigs = std::make_shared<RigTable>();
    rc.observer = std::make_shared<PoseHub>(skeleton, rigs);
    rc.record_queue_capacity = 8192;
    Receiver rx;
    std::string error;
    REQUIRE(rx.start(rc, &error));
    Socket s;
    REQUIRE(s.open(Socket::Type::Udp));
    const Endpoint to{0x7f000001, rx.bound_port()};
    // Two jobs that give different poses, swapped by the consumer while frames flow.
    std::shared_ptr<RigJob> jobs[2] = {make_job(skeleton, target, 2), make_job(skeleton, target, 2)};
    RetargetSettings mirrored;
    mirrored.mirror = true;
    jobs[1]->retargeter.set_settings(mirrored);
    const int rig = rigs->open();
    std::map<uint64_t, int> job_of_id;
    std::map<uint64_t, std::pair<uint64_t, TargetPose>> seen; // sequence -> (job id, pose)
    constexpr uint32_t kFrames = 400;
    for (uint32_t i = 0; i < kFrames; ++i) {
        if (i % 50 == 0) {
            job_of_id[rigs->set_job(rig, jobs[(i / 50) % 2], monotonic_ns())] = int((i / 50) % 2);
        }
        auto bytes = bvh_bytes(2, i, "udp", 0.01f * float(i));
        REQUIRE(s.send_to(bytes.data(), bytes.size(), to) == long(bytes.size()));
        auto take = [&] {
            const RigPose* pose = rigs->latest(rig, monotonic_ns());
            if (pose != nullptr) {
                seen.emplace(pose->sequence, std::make_pair(pose->job_id, pose->pose));
            }
            return pose;
        };
        take(); // whatever is newest, mid-stream
        if (i % 10 == 9) {
            // Every tenth frame, wait for its own pose: at least kFrames / 10 are checked.
            REQUIRE(wait_until(
                [&] {
                    const RigPose* pose = take();
                    return pose != nullptr && pose->sequence == i + 1;
                },
                5000));
        }
    }
    REQUIRE(wait_until([&] { return rx.stats().frames == kFrames; }, 5000));
    rx.stop();
    // Every frame, from the record queue, by sequence: the pose seen for it is its job's retarget.
    AnyFrame frame;
    FrameInfo info;
    auto pose = std::make_unique<SourcePose>();
    size_t checked = 0;
    while (rx.pop_recorded(frame, &info)) {
        auto it = seen.find(info.sequence);
        if (it == seen.end()) {
            continue;
        }
        REQUIRE(job_of_id.count(it->second.first) == 1);
        const RigJob& job = *jobs[job_of_id[it->second.first]];
        pose_from_frame(skeleton, frame.bvh, *pose);
        TargetPose want;
        want.resize(target.size());
        job.retargeter.retarget(*pose, want);
        CHECK(same_local(it->second.second, want));
        ++checked;
    }
    INFO("poses checked: " << checked);
    CHECK(checked >= kFrames / 10);
    CHECK(rigs->runs() == kFrames);
}

TEST_CASE("rig table: consumers opening, swapping jobs and closing on four threads while frames flow and "
          "the receiver restarts: each pose taken is its own job's retarget of its own avatar") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::YXZ);
    const TargetSkeleton target = copy_of_source(skeleton);
    constexpr float kValue[2] = {0.5f, 2.5f}; // each avatar holds one pose: a pose taken is checkable
    // Jobs per avatar, plain and mirrored, and the pose each must give.
    std::shared_ptr<RigJob> jobs[2][2];
    TargetPose want[2][2];
    for (uint32_t a = 0; a < 2; ++a) {
        Fixture f;
        f.send(a, 1, kValue[a]);
        for (int m = 0; m < 2; ++m) {
            jobs[a][m] = make_job(skeleton, target, a);
            RetargetSettings settings;
            settings.mirror = m == 1;
            jobs[a][m]->retargeter.set_settings(settings);
            want[a][m] = expected(f.pipeline, a, skeleton, *jobs[a][m]);
        }
    }
    REQUIRE_FALSE(same_local(want[0][0], want[1][0]));
    REQUIRE_FALSE(same_local(want[0][0], want[0][1]));

    ReceiverConfig rc = axis::test::udp_loopback_config();
    rc.enable_record_queue = false;
    auto rigs = std::make_shared<RigTable>();
    rc.observer = std::make_shared<PoseHub>(skeleton, rigs);
    std::string error;
    auto rx = std::make_unique<Receiver>();
    REQUIRE(rx->start(rc, &error));
    std::atomic<uint16_t> port{rx->bound_port()};
    // The sender outlives the consumers: a consumer still in its waited rounds when the restarts
    // end must keep getting frames (CI's loaded Wine once stopped the sender first, and a wait
    // for a pose that could no longer come failed).
    std::atomic<bool> done{false}, stop_sending{false};
    std::thread sender([&] {
        Socket s;
        if (!s.open(Socket::Type::Udp)) {
            return;
        }
        for (uint32_t i = 0; !stop_sending.load(); ++i) {
            const uint32_t a = i % 2;
            auto bytes = bvh_bytes(a, i, "p" + std::to_string(a), kValue[a]);
            s.send_to(bytes.data(), bytes.size(), Endpoint{0x7f000001, port.load()});
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
    });
    std::atomic<int> wrong{0}, taken{0}, waits_failed{0};
    std::vector<std::thread> consumers;
    for (int t = 0; t < 4; ++t) {
        consumers.emplace_back([&, t] {
            for (int round = 0; round < 3 || !done.load(); ++round) {
                const int rig = rigs->open();
                if (rig < 0) {
                    ++wrong;
                    return;
                }
                for (int k = 0; k < 6; ++k) {
                    const uint32_t a = uint32_t(t + round + k) % 2;
                    const int m = k % 2;
                    const uint64_t id = rigs->set_job(rig, jobs[a][m], monotonic_ns());
                    auto take = [&] {
                        const RigPose* pose = rigs->latest(rig, monotonic_ns());
                        if (pose == nullptr) {
                            return false;
                        }
                        ++taken;
                        if (pose->job_id != id || !same_local(pose->pose, want[a][m])) {
                            ++wrong;
                        }
                        return true;
                    };
                    // The first rounds wait for a pose of each job; later ones swap jobs at once.
                    // The bound only ends a wait that never succeeds.
                    if (round < 3 && !wait_until(take, 30000)) {
                        ++waits_failed;
                    }
                    take();
                }
                rigs->close(rig);
            }
        });
    }
    // Restarts as AxisMocapReceiver does them: a new core Receiver on the same table, rigs open.
    for (int restart = 0; restart < 6; ++restart) {
        REQUIRE(wait_until([&] { return rx->stats().frames > 40; }, 5000));
        rx->stop();
        rx = std::make_unique<Receiver>();
        REQUIRE(rx->start(rc, &error));
        port.store(rx->bound_port());
    }
    REQUIRE(wait_until([&] { return rx->stats().frames > 40; }, 5000));
    done.store(true);
    for (auto& c : consumers) {
        c.join();
    }
    stop_sending.store(true);
    sender.join();
    rx->stop();
    INFO("poses taken: " << taken.load());
    CHECK(wrong.load() == 0);
    CHECK(waits_failed.load() == 0);
    CHECK(taken.load() >= 4 * 3 * 6);
}
