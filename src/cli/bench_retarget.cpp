// Retarget benchmarks (group "retarget"): a full pose from a frame, retargeting onto a 65-bone
// humanoid, the One-Euro pose filter, the interpolation buffer and key reduction, each against a
// same-process baseline.
#include "bench.h"
#include "bench_sample_frame.h"

#include "core/live/rig_table.h"
#include "core/record/key_reduction.h"
#include "core/retarget/auto_map.h"
#include "core/retarget/interpolation_buffer.h"
#include "core/retarget/one_euro_filter.h"
#include "core/retarget/retargeter.h"

#include <array>
#include <cstring>
#include <memory>
#include <string>

namespace axis::cli {

namespace {

// SkeletonProfileHumanoid's 56 bones plus 9 extras (twists, toe ends) = 65, with non-trivial rests.
TargetSkeleton humanoid65() {
    TargetSkeleton t;
    auto add = [&](const std::string& name, const std::string& parent, glm::vec3 pos) {
        BoneTransform r;
        r.position = pos;
        r.rotation = glm::normalize(glm::quat(0.9f, 0.1f * float(t.size() % 3), 0.2f, -0.1f));
        return t.add_bone(name, parent.empty() ? -1 : t.find(parent), r);
    };
    add("Root", "", {0, 0, 0});
    add("Hips", "Root", {0, 1, 0});
    add("Spine", "Hips", {0, 0.1f, 0});
    add("Chest", "Spine", {0, 0.1f, 0});
    add("UpperChest", "Chest", {0, 0.1f, 0});
    add("Neck", "UpperChest", {0, 0.1f, 0});
    add("Head", "Neck", {0, 0.1f, 0});
    add("LeftEye", "Head", {0.03f, 0.05f, 0.05f});
    add("RightEye", "Head", {-0.03f, 0.05f, 0.05f});
    add("Jaw", "Head", {0, 0, 0.05f});
    add("HeadTop", "Head", {0, 0.2f, 0});
    for (std::string s : {"Left", "Right"}) {
        add(s + "Shoulder", "UpperChest", {0.05f, 0.1f, 0});
        add(s + "UpperArm", s + "Shoulder", {0, 0.1f, 0});
        add(s + "UpperArmTwist", s + "UpperArm", {0, 0.1f, 0});
        add(s + "LowerArm", s + "UpperArm", {0, 0.25f, 0});
        add(s + "Hand", s + "LowerArm", {0, 0.25f, 0});
        add(s + "ThumbMetacarpal", s + "Hand", {0, 0.02f, 0.02f});
        add(s + "ThumbProximal", s + "ThumbMetacarpal", {0, 0.03f, 0});
        add(s + "ThumbDistal", s + "ThumbProximal", {0, 0.03f, 0});
        for (std::string f : {"Index", "Middle", "Ring", "Little"}) {
            add(s + f + "Proximal", s + "Hand", {0, 0.08f, 0});
            add(s + f + "Intermediate", s + f + "Proximal", {0, 0.03f, 0});
            add(s + f + "Distal", s + f + "Intermediate", {0, 0.02f, 0});
        }
        add(s + "UpperLeg", "Hips", {0.1f, -0.05f, 0});
        add(s + "LowerLeg", s + "UpperLeg", {0, 0.45f, 0});
        add(s + "Foot", s + "LowerLeg", {0, 0.42f, 0});
        add(s + "Toes", s + "Foot", {0, 0.15f, 0});
        add(s + "ToesEnd", s + "Toes", {0, 0.05f, 0});
        add(s + "LowerLegTwist", s + "LowerLeg", {0, 0.2f, 0});
    }
    return t;
}

void bench_retarget(std::vector<BenchResult>& out, bool quick) {
    const double secs = quick ? 0.02 : 0.1;
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const BvhFrame frame = sample_bvh_frame();
    auto pose = std::make_unique<SourcePose>();
    pose_from_frame(source, frame, *pose);

    // Baseline: a plain copy of 59 bone transforms, what any per-frame pose hand-off costs.
    std::array<BoneTransform, kBoneCount> a{}, b{};
    double copy_ns = measure_ns(
        [&] {
            a[0].position.x += 1e-7f;
            b = a;
            do_not_optimize(b);
        },
        0, secs);

    double pose_ns = measure_ns(
        [&] {
            pose_from_frame(source, frame, *pose);
            do_not_optimize(pose->global_position[58]);
        },
        0, secs);
    out.push_back({"source_pose_from_frame_59", pose_ns, "copy_59_transforms", copy_ns,
                   "\"target_us\":5,\"us\":" + std::to_string(pose_ns / 1000)});

    TargetSkeleton target = humanoid65();
    AutoMapResult map = auto_map(source.kind, target);
    Retargeter rt;
    std::string err;
    if (!rt.setup(source, target, map.mapping, &err)) {
        std::fprintf(stderr, "bench_retarget: %s\n", err.c_str());
        return;
    }
    TargetPose tp;
    tp.resize(target.size());
    double rt_ns = measure_ns(
        [&] {
            rt.retarget(*pose, tp);
            do_not_optimize(tp.local[64].rotation);
        },
        0, secs);
    out.push_back({"retarget_59_onto_65", rt_ns, "copy_59_transforms", copy_ns,
                   "\"target_us\":10,\"us\":" + std::to_string(rt_ns / 1000) +
                       ",\"mapped\":" + std::to_string(map.mapping.mapped_count())});

    // The receive thread's work for rigs retargeted there (live/rig_table.h): four rigs on the
    // frame's avatar, against four plain retargets.
    {
        RigTable table;
        for (int i = 0; i < 4; ++i) {
            auto job = std::make_shared<RigJob>();
            job->retargeter = rt;
            table.set_job(table.open(), std::move(job), 0);
        }
        FrameInfo info;
        double four_ns = measure_ns(
            [&] {
                for (int i = 0; i < 4; ++i) {
                    rt.retarget(*pose, tp);
                    do_not_optimize(tp.local[64].rotation);
                }
            },
            0, secs);
        double table_ns = measure_ns(
            [&] {
                ++info.sequence;
                table.run(info, 0, source, *pose);
                do_not_optimize(info.sequence);
            },
            0, secs);
        out.push_back({"rig_table_run_4_rigs", table_ns, "retarget_59_onto_65_x4", four_ns,
                       "\"overhead_us\":" + std::to_string((table_ns - four_ns) / 1000)});
    }

    RetargetSettings all;
    all.mirror = true;
    all.root_motion = true;
    rt.set_settings(all);
    double rt_all_ns = measure_ns(
        [&] {
            rt.retarget(*pose, tp);
            do_not_optimize(tp.local[64].rotation);
        },
        0, secs);
    out.push_back({"retarget_59_onto_65_mirror_rootmotion", rt_all_ns, "retarget_59_onto_65", rt_ns, ""});

    // One-Euro: frame -> pose -> filter, against frame -> pose.
    auto filter = std::make_unique<PoseFilter>();
    filter->rotation.beta = 0.5f;
    double t = 0;
    double filt_ns = measure_ns(
        [&] {
            pose_from_frame(source, frame, *pose);
            t += 1.0 / 120;
            filter->apply(source, *pose, t);
            do_not_optimize(pose->global_position[58]);
        },
        0, secs);
    out.push_back({"pose_from_frame_plus_one_euro", filt_ns, "source_pose_from_frame_59", pose_ns,
                   "\"overhead_us\":" + std::to_string((filt_ns - pose_ns) / 1000)});

    auto buffer = std::make_unique<InterpolationBuffer>();
    for (int i = 0; i < InterpolationBuffer::kCapacity; ++i) {
        buffer->push(i / 60.0, *pose);
    }
    double rtime = 0.2;
    double sample_ns = measure_ns(
        [&] {
            rtime = rtime > 0.5 ? 0.2 : rtime + 0.0007;
            buffer->sample(source, rtime, *pose);
            do_not_optimize(pose->global_position[58]);
        },
        0, secs);
    out.push_back({"interpolation_buffer_sample", sample_ns, "source_pose_from_frame_59", pose_ns, ""});

    // Key reduction of one 10 s, 90 fps rotation track, per key.
    std::vector<RotationKey> track;
    for (int i = 0; i < 900; ++i) {
        float tt = float(i) / 90;
        track.push_back({tt, glm::angleAxis(0.8f * std::sin(1.3f * tt), glm::vec3(0, 1, 0))});
    }
    std::vector<RotationKey> work;
    double red_ns = measure_ns(
                        [&] {
                            work = track;
                            reduce_keys(work, 0.1f);
                            do_not_optimize(work.size());
                        },
                        0, secs) /
                    double(track.size());
    out.push_back({"key_reduction_per_key", red_ns, "copy_59_transforms", copy_ns, ""});
}

} // namespace

AXIS_BENCH(retarget, "retarget", bench_retarget);

} // namespace axis::cli
