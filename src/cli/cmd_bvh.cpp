// axis-mocap bvh: the BVH frames of one avatar of a capture (or raw stream) file, written as a
// BVH motion file on the Axis skeleton the stream used.
#include "command.h"
#include "net_cli.h"
#include "output_file.h"

#include "core/io/bvh_file.h"
#include "core/record/take_recorder.h"
#include "core/retarget/axis_space.h"
#include "core/retarget/source_pose.h"

#include <cstdio>
#include <memory>
#include <string>

namespace axis::cli {

namespace {

// The skeleton of the stream: its kind and order, and the joint offsets its first frame carries.
SourceSkeleton stream_skeleton(SkeletonKind kind, RotationOrder order, const BvhFrame& first) {
    SourceSkeleton skeleton = SourceSkeleton::standard(kind, order);
    if (!first.with_disp) {
        return skeleton;
    }
    for (int b = 1; b < kBoneCount && b < first.joint_count(); ++b) {
        skeleton.rest_offsets[size_t(b)] = axis_to_godot_position(first.position(b));
    }
    return skeleton;
}

int run_bvh(int argc, char** argv) {
    std::string file, out_path;
    int64_t avatar = -1;
    RotationOrder order = kDefaultRotationOrder;
    int skeleton_choice = 0;
    double rate = 60;
    ArgParser args(
        "bvh", "FILE -o OUT.bvh [--avatar N] [--order YXZ] [--skeleton studio|neuron] [--rate HZ]",
        "One avatar's BVH frames of a capture (.axcap) or raw stream file as a BVH motion file.\n"
        "Without --avatar, the first avatar with a BVH frame. Joint offsets come from the stream when\n"
        "its frames carry displacement, else from the standard skeleton. Frames missing from the\n"
        "stream (frame_index gaps) repeat the previous pose, so the file keeps the stream's timing.");
    args.single_positional("FILE", "a capture or raw stream file (- for stdin)", file);
    args.text("-o,--output", "OUT.bvh", "the BVH file to write (required)", out_path);
    bool force = false;
    args.flag("--force", "overwrite OUT.bvh if it exists (never FILE itself)", force);
    args.integer("--avatar", "N", "this avatar index (default: the first with a BVH frame)", 0, UINT32_MAX,
                 avatar);
    add_order_option(args, "the stream's BVH rotation order (default YXZ)", {&order});
    args.choice("--skeleton", "the stream's skeleton: Axis Studio or Axis Neuron (default studio)",
                {"studio", "neuron"}, skeleton_choice);
    args.number("--rate", "HZ", "frame rate when FILE has no receive times (raw files); default 60", 0.001,
                10000, rate);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (file.empty()) {
        return args.usage_error("no FILE");
    }
    if (out_path.empty()) {
        return args.usage_error("no output: give -o OUT.bvh");
    }
    if (std::string why; !output_allowed(out_path, force, {file}, why)) {
        print_error("bvh", why);
        return kExitError;
    }
    const SkeletonKind kind = skeleton_choice == 1 ? SkeletonKind::AxisNeuron : SkeletonKind::AxisStudio;
    FileFrameReader reader;
    std::string error;
    if (!reader.open(file, &error)) {
        print_error("bvh", error);
        return kExitError;
    }
    auto frame = std::make_unique<AnyFrame>();
    auto pose = std::make_unique<SourcePose>();
    TakeRecorder take;
    SourceSkeleton skeleton;
    bool started = false;
    uint32_t last_index = 0;
    uint64_t frames = 0, filled = 0;
    double t = 0, last_time = 0;
    while (reader.next(*frame, t)) {
        if (frame->kind != FrameKind::Bvh && frame->kind != FrameKind::BvhString) {
            continue;
        }
        if (avatar < 0) {
            avatar = frame->avatar_index();
        }
        if (int64_t(frame->avatar_index()) != avatar) {
            continue;
        }
        const BvhFrame& bvh = frame->bvh;
        // String frames carry no frame_index: count them.
        const uint32_t index = frame->kind == FrameKind::Bvh ? bvh.frame_index : uint32_t(frames + filled);
        // Captures: the receive time. Raw files have none: the frame_index at --rate.
        const double time = reader.is_capture() ? t : double(index) / rate;
        if (!started) {
            skeleton = stream_skeleton(kind, order, bvh);
            take.begin_source(skeleton, bvh.with_disp);
            started = true;
        } else {
            const uint32_t step = index - last_index;
            if (step == 0 || step >= 0x80000000u || !(time > last_time)) {
                continue; // a repeated or older frame
            }
            // Missing frames hold the previous pose at their own times: BVH has one frame time.
            for (uint32_t k = 1; k < step; ++k, ++filled) {
                take.add_source_pose(last_time + (time - last_time) * double(k) / double(step),
                                     last_index + k, *pose);
            }
        }
        pose_from_frame(skeleton, bvh, *pose);
        if (take.add_source_pose(time, index, *pose)) {
            ++frames;
        }
        last_index = index;
        last_time = time;
    }
    if (reader.read_failed()) {
        print_error("bvh", "reading " + file + " failed part-way: " + reader.error());
        return kExitError;
    }
    if (!started || frames == 0) {
        print_error("bvh", "no BVH frame" + (avatar >= 0 ? " of avatar " + std::to_string(avatar) : "") +
                               " in " + file);
        return kExitError;
    }
    BvhFile out;
    const double frame_time = reader.is_capture() ? 0 : 1.0 / rate; // captures: the mean interval
    if (!take.to_bvh(out, frame_time, &error) || !write_bvh_file(out_path, out, &error)) {
        print_error("bvh", error);
        return kExitError;
    }
    std::fprintf(stderr, "bvh: avatar %lld, %llu frames (%llu missing filled), %.6f s per frame -> %s\n",
                 static_cast<long long>(avatar), static_cast<unsigned long long>(frames + filled),
                 static_cast<unsigned long long>(filled), out.frame_time, out_path.c_str());
    return kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(bvh, "bvh",
                 "bvh FILE -o OUT.bvh [--avatar N] [--order YXZ]   one avatar's motion -> BVH file", run_bvh);

} // namespace axis::cli
