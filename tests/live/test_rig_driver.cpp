// RigDriver (live/rig_driver.h): which route a frame takes to a rig's bones, decided in one place.
// The driver runs against a real RigTable fed by a real FramePipeline with encoded frames (the
// writer runs on this thread, so every pass is deterministic), and once through a Receiver on
// loopback UDP; its frames on the caller's route come from a real PerformerFeed.
#include "core/live/pose_hub.h"
#include "core/live/rig_driver.h"
#include "core/net/frame_pipeline.h"
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/retarget/auto_map.h"
#include "net/net_test_util.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>
#include <memory>

using namespace axis;
using axis::test::bvh_bytes;
using axis::test::copy_of_source;
using axis::test::rig_with_root;
using axis::test::same_local;
using axis::test::wait_until;

namespace {

constexpr int64_t kMs = 1000000;
constexpr int kStable = RigDriver::kRigStableFrames;

// The receiver side on this thread: a FramePipeline that runs a RigTable's jobs as it decodes, and
// a PerformerFeed decoding its newest frames for the caller's route, as AxisMocapReceiver has them.
struct PipelineSource final : RigSource {
    SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::YXZ);
    std::shared_ptr<RigTable> rigs = std::make_shared<RigTable>();
    std::shared_ptr<PoseHub> hub = std::make_shared<PoseHub>(skeleton, rigs);
    FramePipeline pipeline;
    Framer framer;
    PerformerFeed feed;
    int64_t now = 0;

    PipelineSource() {
        PipelineOptions o;
        o.observer = hub;
        pipeline.reset(o);
        feed.set_hub(hub);
    }
    const std::shared_ptr<RigTable>& rig_table() override { return rigs; }
    const PerformerFrame* latest_frame(int64_t avatar) override { return feed.latest(avatar); }
    // A frame of avatar 0 whose values move with its index.
    void send(uint32_t index) {
        auto bytes = bvh_bytes(0, index, "p0", 0.25f * float(index));
        now += 8 * kMs;
        pipeline.feed(framer, bytes.data(), bytes.size(), now);
    }
};

// One rig as a modifier has it: its skeleton, retargeter, live pose (what the retarget reads of it
// is handed to the driver each pass) and driver.
struct Rig {
    TargetSkeleton target;
    Retargeter rt;
    RigDriver driver;
    TargetPose given;
    UndrivenBones undriven;
    bool receive_thread = true;

    Rig(const SourceSkeleton& s, const TargetSkeleton& t, UndrivenBones u = UndrivenBones::Reference,
        double delay_s = 0.0)
        : target(t), undriven(u) {
        REQUIRE(rt.setup(s, target, auto_map(s.kind, target).mapping));
        driver.configure(target.size(), OneEuroParams(), false, delay_s);
        given.resize(target.size());
    }
    RigDriver::Drive pass(RigSource& source, const SourceSkeleton& s, int64_t now_ns) {
        DriveInput in;
        in.source = &source;
        in.avatar = 0;
        in.skeleton = &s;
        in.retargeter = &rt;
        in.undriven = undriven;
        in.receive_thread = receive_thread;
        in.given = rt.reads_given(undriven) ? &given : nullptr; // as the modifier reads it
        in.now_ns = now_ns;
        return driver.drive(in);
    }
    RigDriver::Drive pass(PipelineSource& source) { return pass(source, source.skeleton, source.now); }
    // The newest frame of `source` retargeted here from the rig's live pose: what either route shows.
    TargetPose expected(PipelineSource& source) const {
        BvhFrame latest;
        REQUIRE(source.pipeline.latest_bvh(0, latest, nullptr));
        auto pose = std::make_unique<SourcePose>();
        pose_from_frame(source.skeleton, latest, *pose);
        TargetPose out;
        out.resize(target.size());
        if (undriven == UndrivenBones::Given) {
            out.local = given.local;
        }
        rt.retarget(*pose, out, undriven);
        return out;
    }
    // Passes, each after a new frame, until the receive thread's route is taken; the frame index
    // that came next.
    uint32_t until_receive_thread(PipelineSource& source, uint32_t index) {
        for (int i = 0; i < kStable + 3; ++i) {
            source.send(index++);
            if (pass(source).route == Route::ReceiveThread) {
                return index;
            }
        }
        FAIL("the receive thread's route was never taken");
        return index;
    }
};

// A Root turned 40 degrees above the Hips: what retarget(Given) reads of a Rigify or Unreal rig.
BoneTransform turned_root(float degrees) {
    BoneTransform root;
    root.rotation = glm::angleAxis(glm::radians(degrees), glm::vec3(0, 1, 0));
    root.position = glm::vec3(0.5f, 0, -1);
    return root;
}

} // namespace

TEST_CASE("rig driver: the job is handed only once the setup held still kRigStableFrames passes") {
    PipelineSource source;
    Rig rig(source.skeleton, copy_of_source(source.skeleton));
    CHECK(rig.pass(source).route == Route::None); // no frame yet: nothing to write
    uint32_t index = 1;
    for (int i = 1; i < kStable; ++i) {
        source.send(index++);
        const RigDriver::Drive d = rig.pass(source);
        CHECK(d.route == Route::CallerThread);
        REQUIRE(d.pose != nullptr);
        CHECK(same_local(*d.pose, rig.expected(source)));
        CHECK_FALSE(rig.driver.has_job());
    }
    CHECK(rig.driver.jobs_handed() == 0);
    CHECK(rig.driver.rig_slot() == -1);
    // The pass after kRigStableFrames still ones hands the job; it has no frame yet, so this pass
    // is the caller's work once more.
    source.send(index++);
    CHECK(rig.pass(source).route == Route::CallerThread);
    CHECK(rig.driver.has_job());
    CHECK(rig.driver.jobs_handed() == 1);
    CHECK(rig.driver.rig_slot() == 0);
    CHECK(source.rigs->runs() == 0);
    for (int i = 0; i < 5; ++i) {
        source.send(index++);
        const RigDriver::Drive d = rig.pass(source);
        CHECK(d.route == Route::ReceiveThread);
        REQUIRE(d.pose != nullptr);
        CHECK(same_local(*d.pose, rig.expected(source)));
        // A render frame between two stream frames shows the same pose, and makes no new job.
        CHECK(rig.pass(source).pose == d.pose);
    }
    CHECK(source.rigs->runs() == 5);
    CHECK(rig.driver.jobs_handed() == 1);
}

TEST_CASE("rig driver: a moved rig part the retarget reads drops the job and falls back in the same pass") {
    PipelineSource source;
    Rig rig(source.skeleton, rig_with_root(source.skeleton), UndrivenBones::Given);
    REQUIRE(rig.rt.reads_given(UndrivenBones::Given));
    rig.given.local[0] = turned_root(40);
    uint32_t index = rig.until_receive_thread(source, 1);
    const int hips = rig.rt.target_hips();
    {
        const RigDriver::Drive d = rig.pass(source);
        REQUIRE(d.route == Route::ReceiveThread);
        CHECK(same_local(*d.pose, rig.expected(source)));
    }
    // A part the retarget does not read (a driven bone's own pose, which it overwrites) may move.
    REQUIRE(rig.rt.given_reads()[size_t(hips)] != Retargeter::kGivenTransform);
    rig.given.local[size_t(hips)].rotation = glm::angleAxis(1.0f, glm::vec3(1, 0, 0));
    CHECK(rig.pass(source).route == Route::ReceiveThread);
    // An animation turns the Root: this very pass is the caller's, under the turned Root.
    rig.given.local[0] = turned_root(70);
    const RigDriver::Drive moved = rig.pass(source);
    CHECK(moved.route == Route::CallerThread);
    CHECK_FALSE(rig.driver.has_job());
    REQUIRE(moved.pose != nullptr);
    const TargetPose want = rig.expected(source);
    CHECK(same_local(*moved.pose, want));
    CHECK(moved.pose->global[size_t(hips)].rotation == want.global[size_t(hips)].rotation);
    // The receive thread stopped working for the rig.
    const uint64_t runs = source.rigs->runs();
    source.send(index++);
    CHECK(source.rigs->runs() == runs);
    // Turning every pass keeps the work here; once it holds still, a new job with the new Root.
    for (int i = 0; i < 2 * kStable; ++i) {
        rig.given.local[0] = turned_root(70 + float(i));
        source.send(index++);
        const RigDriver::Drive d = rig.pass(source);
        CHECK(d.route == Route::CallerThread);
        CHECK(same_local(*d.pose, rig.expected(source)));
    }
    CHECK(source.rigs->runs() == runs);
    index = rig.until_receive_thread(source, index);
    const RigDriver::Drive again = rig.pass(source);
    CHECK(again.route == Route::ReceiveThread);
    CHECK(same_local(*again.pose, rig.expected(source)));
    CHECK(rig.driver.jobs_handed() == 2);
}

TEST_CASE("rig driver: an interpolation delay, or the switch off, never uses the receive thread") {
    PipelineSource source;
    Rig delayed(source.skeleton, copy_of_source(source.skeleton), UndrivenBones::Reference, 0.05);
    Rig switched_off(source.skeleton, copy_of_source(source.skeleton));
    switched_off.receive_thread = false;
    for (uint32_t index = 1; index <= uint32_t(4 * kStable); ++index) {
        source.send(index);
        for (Rig* rig : {&delayed, &switched_off}) {
            const RigDriver::Drive d = rig->pass(source);
            CHECK(d.route == Route::CallerThread);
            CHECK(d.pose != nullptr);
            CHECK_FALSE(rig->driver.has_job());
            CHECK(rig->driver.rig_slot() == -1);
        }
    }
    CHECK(delayed.driver.jobs_handed() == 0);
    CHECK(switched_off.driver.jobs_handed() == 0);
    CHECK(source.rigs->runs() == 0);
    CHECK(source.rigs->open() == 0); // no rig of the table was taken
    // Turned on again, the switched-off rig goes over to the receive thread as a new setup does.
    switched_off.receive_thread = true;
    switched_off.until_receive_thread(source, 1000);
}

TEST_CASE("rig driver: another rig table (another receiver) stops the old job and reopens a rig there") {
    auto first = std::make_unique<PipelineSource>();
    PipelineSource second;
    Rig rig(first->skeleton, copy_of_source(first->skeleton));
    rig.until_receive_thread(*first, 1);
    CHECK(first->rigs->open() == 1); // rig 0 is the driver's
    first->rigs->close(1);
    // Now following the second receiver: its first pass is the caller's, and the first table's
    // job stopped at once.
    second.send(1);
    CHECK(rig.pass(second).route == Route::CallerThread);
    CHECK_FALSE(rig.driver.has_job());
    const uint64_t runs = first->rigs->runs();
    first->send(100);
    CHECK(first->rigs->runs() == runs);
    const uint32_t index = rig.until_receive_thread(second, 2);
    CHECK(second.rigs->runs() == 1);
    CHECK(rig.driver.rig_slot() == 0);
    CHECK(first->rigs->open() == 0); // given back to the first table
    CHECK(same_local(*rig.pass(second).pose, rig.expected(second)));
    // A table freed under the driver (its receiver freed) is simply no owner any more.
    auto third = std::make_unique<PipelineSource>();
    rig.until_receive_thread(*third, 1);
    third.reset();
    second.send(index);
    CHECK(rig.pass(second).route == Route::CallerThread);
    rig.until_receive_thread(second, index + 1);
    CHECK(second.rigs->open() == 1);
}

TEST_CASE("rig driver: release stops the job and frees the rig, as does the driver's end") {
    PipelineSource source;
    uint32_t index = 1;
    {
        Rig rig(source.skeleton, copy_of_source(source.skeleton));
        index = rig.until_receive_thread(source, index);
        const int slot = rig.driver.rig_slot();
        REQUIRE(slot == 0);
        rig.driver.release();
        CHECK(rig.driver.rig_slot() == -1);
        CHECK_FALSE(rig.driver.has_job());
        const uint64_t runs = source.rigs->runs();
        source.send(index++);
        CHECK(source.rigs->runs() == runs);
        // The next pass is a new setup's: kRigStableFrames passes on the caller's route first.
        CHECK(rig.pass(source).route == Route::CallerThread);
        CHECK(rig.driver.rig_slot() == -1);
        index = rig.until_receive_thread(source, index);
        CHECK(rig.driver.rig_slot() == slot);
    }
    // The Rig (its driver) is gone: its rig is free again, and nothing runs for it.
    const uint64_t runs = source.rigs->runs();
    source.send(index);
    CHECK(source.rigs->runs() == runs);
    CHECK(source.rigs->open() == 0);
}

TEST_CASE("rig driver: either route gives the same pose bit for bit, with and without a turned Root") {
    PipelineSource source;
    for (const UndrivenBones undriven : {UndrivenBones::Reference, UndrivenBones::Given}) {
        CAPTURE(int(undriven));
        const TargetSkeleton target = rig_with_root(source.skeleton);
        Rig threaded(source.skeleton, target, undriven);
        Rig here(source.skeleton, target, undriven);
        here.receive_thread = false;
        for (Rig* rig : {&threaded, &here}) {
            rig->given.local[0] = turned_root(40);
        }
        uint32_t index = threaded.until_receive_thread(source, 1);
        int compared = 0;
        for (int i = 0; i < 6; ++i, ++index) {
            source.send(index);
            const RigDriver::Drive a = threaded.pass(source);
            const RigDriver::Drive b = here.pass(source);
            REQUIRE(a.route == Route::ReceiveThread);
            REQUIRE(b.route == Route::CallerThread);
            CHECK(same_local(*a.pose, *b.pose));
            CHECK(same_local(*a.pose, threaded.expected(source)));
            ++compared;
        }
        CHECK(compared == 6);
        threaded.driver.release();
    }
}

namespace {

// The receiver side as AxisMocapReceiver has it: a core Receiver on loopback UDP whose thread runs
// the table's jobs, and a PerformerFeed handing it the performer skeleton.
struct ReceiverSource final : RigSource {
    std::shared_ptr<RigTable> rigs = std::make_shared<RigTable>();
    Receiver rx;
    PerformerFeed feed;

    const std::shared_ptr<RigTable>& rig_table() override { return rigs; }
    const PerformerFrame* latest_frame(int64_t avatar) override { return feed.latest(avatar); }
};

} // namespace

TEST_CASE("rig driver: over loopback UDP, the receive thread's pose is the caller's retarget of that frame") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio, RotationOrder::YXZ);
    ReceiverSource source;
    auto hub = std::make_shared<PoseHub>(skeleton, source.rigs);
    source.feed.set_hub(hub);
    ReceiverConfig rc = axis::test::udp_loopback_config();
    rc.enable_record_queue = false;
    rc.observer = hub;
    std::string error;
    REQUIRE(source.rx.start(rc, &error));
    Socket s;
    REQUIRE(s.open(Socket::Type::Udp));
    const Endpoint to{0x7f000001, source.rx.bound_port()};
    const TargetSkeleton target = rig_with_root(skeleton);
    Rig threaded(skeleton, target, UndrivenBones::Given);
    Rig here(skeleton, target, UndrivenBones::Given);
    here.receive_thread = false;
    for (Rig* rig : {&threaded, &here}) {
        rig->given.local[0] = turned_root(25);
    }
    constexpr uint32_t kFrames = 40;
    uint64_t runs_wanted = 0;
    int compared = 0;
    for (uint32_t i = 0; i < kFrames; ++i) {
        auto bytes = bvh_bytes(0, i, "udp", 0.03f * float(i));
        REQUIRE(s.send_to(bytes.data(), bytes.size(), to) == long(bytes.size()));
        runs_wanted += threaded.driver.has_job() ? 1 : 0;
        // Both routes have this frame before the passes: the feed's newest, and the job's run.
        REQUIRE(wait_until(
            [&] {
                const PerformerFrame* f = source.latest_frame(0);
                return f != nullptr && f->frame_index == i && source.rigs->runs() == runs_wanted;
            },
            5000));
        const RigDriver::Drive a = threaded.pass(source, skeleton, monotonic_ns());
        const RigDriver::Drive b = here.pass(source, skeleton, monotonic_ns());
        REQUIRE(b.route == Route::CallerThread);
        if (a.route == Route::ReceiveThread) {
            CHECK(same_local(*a.pose, *b.pose));
            ++compared;
        }
    }
    source.rx.stop();
    INFO("frames compared: " << compared);
    CHECK(compared >= int(kFrames) - kStable - 3);
    CHECK(source.rigs->runs() == runs_wanted);
}
