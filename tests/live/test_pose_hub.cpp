// PoseHub (live/pose_hub.h): every BVH frame posed once, on the writer thread, with the session's
// skeleton; readers get whole poses of the avatar they ask for, never another's; the rigs run on
// the pose just made. Driven through a FramePipeline with real encoded frames, through a Receiver
// on real loopback UDP, and with a writer and readers on two threads (run under TSan by
// tests/run_all.sh).
#include "core/live/pose_hub.h"
#include "core/live/rig_table.h"
#include "core/net/frame_pipeline.h"
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/protocol/decoder.h"
#include "core/retarget/auto_map.h"
#include "net/net_test_util.h"
#include "retarget/retarget_test_util.h"

#include <atomic>
#include <doctest/doctest.h>
#include <memory>
#include <thread>

using namespace axis;
using axis::test::bvh_bytes;
using axis::test::wait_until;

namespace {

constexpr int64_t kMs = 1000000;

bool same_pose(const SourcePose& a, const SourcePose& b) {
    for (int i = 0; i < kBoneCount; ++i) {
        if (a.local_rotation[size_t(i)] != b.local_rotation[size_t(i)] ||
            a.local_position[size_t(i)] != b.local_position[size_t(i)] ||
            a.global_rotation[size_t(i)] != b.global_rotation[size_t(i)] ||
            a.global_position[size_t(i)] != b.global_position[size_t(i)]) {
            return false;
        }
    }
    return true;
}

// The frame the bytes carry, decoded, and its pose on `skeleton`: what a reader must get for it.
struct Expected {
    BvhFrame frame;
    SourcePose pose;
};

std::unique_ptr<Expected> expected_of(const std::vector<uint8_t>& bytes, const SourceSkeleton& skeleton) {
    Framer framer;
    framer.feed(bytes.data(), bytes.size());
    RawFrame raw;
    REQUIRE(framer.next(raw));
    auto any = std::make_unique<AnyFrame>();
    REQUIRE(decode(raw, *any, nullptr));
    auto out = std::make_unique<Expected>();
    out->frame = any->bvh;
    pose_from_frame(skeleton, out->frame, out->pose);
    return out;
}

// A hub in front of which the calls are counted, with the thread each came from: which thread
// poses, and how often.
class CountingObserver final : public FrameObserver {
  public:
    explicit CountingObserver(std::shared_ptr<PoseHub> hub) : hub_(std::move(hub)) {}
    void begin_session(int slots) override { hub_->begin_session(slots); }
    void on_bvh_frame(int slot, const BvhFrame& frame, const FrameInfo& info) override {
        if (std::this_thread::get_id() != reader_thread_) {
            frames_off_reader.fetch_add(1);
        }
        frames.fetch_add(1);
        hub_->on_bvh_frame(slot, frame, info);
    }
    std::atomic<uint64_t> frames{0};
    std::atomic<uint64_t> frames_off_reader{0};

  private:
    std::shared_ptr<PoseHub> hub_;
    const std::thread::id reader_thread_ = std::this_thread::get_id();
};

} // namespace

TEST_CASE("pose hub: each BVH frame is posed once with the session's skeleton; readers copy only news") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::ZXY);
    auto hub = std::make_shared<PoseHub>(skeleton);
    FramePipeline p;
    PipelineOptions o;
    o.observer = hub;
    p.reset(o);
    Framer framer;
    auto frame = std::make_unique<PerformerFrame>();
    CHECK(hub->latest(0, 0, *frame) == LatestPose::None); // nothing yet
    for (uint32_t i = 1; i <= 3; ++i) {
        auto bytes = bvh_bytes(0, 10 + i, "a", 0.7f * float(i));
        p.feed(framer, bytes.data(), bytes.size(), int64_t(i) * kMs);
        REQUIRE(hub->latest(0, 0, *frame) == LatestPose::Fresh);
        CHECK(frame->frame_index == 10 + i);
        CHECK(frame->sequence == i);
        CHECK(frame->receive_ns == int64_t(i) * kMs);
        // The pose is the decode of that very frame with that skeleton.
        CHECK(same_pose(frame->pose, expected_of(bytes, skeleton)->pose));
    }
    CHECK(hub->poses() == 3);
    // A Calc frame is not posed; another avatar's frame is posed into its own slot.
    auto calc = axis::test::calc_bytes(0, 4, "a");
    p.feed(framer, calc.data(), calc.size(), 4 * kMs);
    CHECK(hub->poses() == 3);
    CHECK(hub->latest(3, 0, *frame) == LatestPose::None);
    // The sequence the reader has: nothing copied.
    frame->frame_index = 99;
    CHECK(hub->latest(0, 3, *frame) == LatestPose::Unchanged);
    CHECK(frame->frame_index == 99);
    // A new session forgets the last one's poses: its sequences start again at 1.
    p.reset(o);
    CHECK(hub->latest(0, 0, *frame) == LatestPose::None);
    auto next = bvh_bytes(0, 50, "a");
    p.feed(framer, next.data(), next.size(), 5 * kMs);
    REQUIRE(hub->latest(0, 3, *frame) == LatestPose::Fresh);
    CHECK(frame->sequence == 1);
    CHECK(frame->frame_index == 50);
    CHECK(hub->poses() == 4);
}

TEST_CASE("pose hub: over loopback UDP every frame is posed exactly once, on the receive thread") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    auto hub = std::make_shared<PoseHub>(skeleton);
    auto counting = std::make_shared<CountingObserver>(hub);
    ReceiverConfig rc = axis::test::udp_loopback_config();
    rc.observer = counting;
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(rx.start(rc, &error), error);
    Socket s;
    REQUIRE(s.open(Socket::Type::Udp));
    const Endpoint to{0x7f000001, rx.bound_port()};
    constexpr uint32_t kFrames = 200;
    auto frame = std::make_unique<PerformerFrame>();
    for (uint32_t i = 0; i < kFrames; ++i) {
        auto bytes = bvh_bytes(i % 2, i, "p" + std::to_string(i % 2), 0.01f * float(i));
        REQUIRE(s.send_to(bytes.data(), bytes.size(), to) == long(bytes.size()));
        hub->latest(i % 2, 0, *frame); // a reader on this thread meanwhile
        if (i % 20 == 19) {
            REQUIRE(wait_until([&] { return hub->poses() == i + 1; }, 5000));
        }
    }
    REQUIRE(wait_until([&] { return rx.stats().frames == kFrames; }, 5000));
    rx.stop();
    CHECK(hub->poses() == kFrames);
    CHECK(counting->frames.load() == kFrames);
    CHECK(counting->frames_off_reader.load() == kFrames); // none on the reader's thread
    // The newest pose of each avatar is its newest frame's.
    for (uint32_t a = 0; a < 2; ++a) {
        BvhFrame raw;
        FrameInfo info;
        REQUIRE(rx.latest_bvh(a, raw, &info));
        REQUIRE(hub->latest(a, 0, *frame) == LatestPose::Fresh);
        CHECK(frame->sequence == info.sequence);
        CHECK(frame->sequence == kFrames / 2);
        auto want = std::make_unique<SourcePose>();
        pose_from_frame(skeleton, raw, *want);
        CHECK(same_pose(frame->pose, *want));
    }
}

TEST_CASE("pose hub: a reader on another thread never sees a torn pose nor another avatar's, while two "
          "avatars take turns in one slot") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    PoseHub hub(skeleton);
    hub.begin_session(1);
    // Four poses per avatar, far apart: a pose mixed of two frames, or of two avatars, matches none.
    std::unique_ptr<Expected> frames[2][4];
    for (uint32_t a = 0; a < 2; ++a) {
        for (int k = 0; k < 4; ++k) {
            frames[a][k] =
                expected_of(bvh_bytes(a, uint32_t(k), "p", 3.0f * float(k) + 40.0f * float(a)), skeleton);
        }
    }
    std::atomic<bool> done{false};
    std::atomic<uint64_t> written{0};
    std::thread writer([&] {
        uint64_t sequence[2] = {0, 0};
        for (uint32_t i = 0; i < 20000; ++i) {
            // The slot changes hands every 16 frames, as a recycled pipeline slot does.
            const uint32_t a = (i / 16) % 2;
            const Expected& e = *frames[a][i % 4];
            FrameInfo info;
            info.kind = FrameKind::Bvh;
            info.avatar_index = a;
            info.sequence = ++sequence[a];
            info.receive_ns = int64_t(i);
            hub.on_bvh_frame(0, e.frame, info);
            written.fetch_add(1);
        }
        done.store(true);
    });
    uint64_t reads = 0, torn = 0, wrong_avatar = 0;
    auto frame = std::make_unique<PerformerFrame>();
    while (!done.load() || reads == 0) {
        for (uint32_t a = 0; a < 2; ++a) {
            if (hub.latest(a, 0, *frame) != LatestPose::Fresh) {
                continue;
            }
            ++reads;
            const uint32_t k = frame->frame_index;
            if (k >= 4) {
                ++torn;
                continue;
            }
            if (!same_pose(frame->pose, frames[a][k]->pose)) {
                ++(same_pose(frame->pose, frames[1 - a][k]->pose) ? wrong_avatar : torn);
            }
        }
    }
    writer.join();
    INFO("reads: " << reads);
    CHECK(reads > 0);
    CHECK(torn == 0);
    CHECK(wrong_avatar == 0);
    CHECK(hub.poses() == written.load());
}

TEST_CASE("pose hub: a recycled pipeline slot never hands out the last avatar's pose") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    auto hub = std::make_shared<PoseHub>(skeleton);
    FramePipeline p;
    PipelineOptions o;
    o.max_avatars = 1;
    o.observer = hub;
    p.reset(o);
    Framer framer;
    auto first = bvh_bytes(0, 1, "a", 2.0f);
    p.feed(framer, first.data(), first.size(), kMs);
    auto frame = std::make_unique<PerformerFrame>();
    REQUIRE(hub->latest(0, 0, *frame) == LatestPose::Fresh);
    // Avatar 5 comes after avatar 0 fell silent: it takes avatar 0's only slot.
    auto other = bvh_bytes(5, 1, "b", 9.0f);
    p.feed(framer, other.data(), other.size(), 500 * kMs);
    REQUIRE(p.stats().avatar_slots_reused == 1);
    CHECK(hub->latest(0, 0, *frame) == LatestPose::None);
    REQUIRE(hub->latest(5, 0, *frame) == LatestPose::Fresh);
    CHECK(same_pose(frame->pose, expected_of(other, skeleton)->pose));
    CHECK_FALSE(same_pose(frame->pose, expected_of(first, skeleton)->pose));
}

TEST_CASE("pose hub: the rigs run right after posing, on that very pose") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::XZY);
    const TargetSkeleton target = axis::test::copy_of_source(skeleton);
    auto rigs = std::make_shared<RigTable>();
    auto hub = std::make_shared<PoseHub>(skeleton, rigs);
    FramePipeline p;
    PipelineOptions o;
    o.observer = hub;
    p.reset(o);
    auto job = std::make_shared<RigJob>();
    job->avatar = 2;
    REQUIRE(job->retargeter.setup(skeleton, target, auto_map(skeleton.kind, target).mapping));
    const int rig = rigs->open();
    rigs->set_job(rig, job, 0);
    Framer framer;
    auto frame = std::make_unique<PerformerFrame>();
    for (uint32_t i = 1; i <= 4; ++i) {
        auto bytes = bvh_bytes(2, i, "r", 1.3f * float(i));
        p.feed(framer, bytes.data(), bytes.size(), int64_t(i) * kMs);
        // By the time the pose is out, the rig's retarget of it is too: one pass of the writer.
        REQUIRE(hub->latest(2, 0, *frame) == LatestPose::Fresh);
        const RigPose* pose = rigs->latest(rig, int64_t(i) * kMs);
        REQUIRE(pose != nullptr);
        CHECK(pose->sequence == frame->sequence);
        CHECK(pose->frame_index == frame->frame_index);
        TargetPose want;
        want.resize(target.size());
        job->retargeter.retarget(frame->pose, want);
        for (size_t b = 0; b < want.local.size(); ++b) {
            CHECK(pose->pose.local[b].rotation == want.local[b].rotation);
            CHECK(pose->pose.local[b].position == want.local[b].position);
        }
    }
    CHECK(rigs->runs() == 4);
    CHECK(hub->poses() == 4);
}
