// axis-mocap bvh: the BVH frames of one avatar of a capture (or raw stream) file, written as a
// BVH motion file on the Axis skeleton the stream used. The frames come from the reader `decode`
// uses (FileFrameReader) and go through the one BVH exporter (core/record/bvh_export.h), frame by
// frame: memory does not grow with the file.
#include "command.h"
#include "net_cli.h"
#include "output_file.h"

#include "core/record/bvh_export.h"
#include "core/retarget/axis_space.h"
#include "core/retarget/source_pose.h"

#include <cmath>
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
        "One avatar's BVH frames of a capture (.axcap) or raw stream file as a BVH motion file: one BVH\n"
        "frame per decoded frame, in frame_index order. Without --avatar, the first avatar with a BVH\n"
        "frame. Joint offsets come from the stream when its frames carry displacement, else from the\n"
        "standard skeleton. Up to " +
            std::to_string(kMaxFilledFrames) +
            " frames missing in a row (a frame_index gap) repeat the previous pose, so the\n"
            "file keeps the stream's timing; a longer gap or a frame_index that goes back (a new\n"
            "session) is a break: the next segment follows in the same file, and stderr says where.\n"
            "A non-finite value repeats the channel's last finite one.");
    args.single_positional("FILE", "a capture or raw stream file (- for stdin)", file);
    args.text("-o,--output", "OUT.bvh", "the BVH file to write (required)", out_path);
    bool force = false;
    args.flag("--force", "overwrite OUT.bvh if it exists (never FILE itself)", force);
    args.integer("--avatar", "N", "this avatar index (default: the first with a BVH frame)", 0, UINT32_MAX,
                 avatar);
    add_order_option(args, "the stream's BVH rotation order (default YXZ)", {&order});
    args.choice("--skeleton", "the stream's skeleton: Axis Studio or Axis Neuron (default studio)",
                {"studio", "neuron"}, skeleton_choice);
    args.number("--rate", "HZ",
                "the stream's frame rate (default: fitted to a capture's receive times; raw files, or a "
                "capture whose times give none: 60)",
                0.001, 10000, rate);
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
    BvhFileOutput out;
    BvhExport bvh;
    SourceSkeleton skeleton;
    bool started = false;
    uint32_t strings = 0; // string frames carry no frame_index: they are numbered in order
    double t = 0;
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
        const BvhFrame& f = frame->bvh;
        if (!started) {
            // The output is opened at the first frame: no frame, no file.
            skeleton = stream_skeleton(kind, order, f);
            if (!out.open(out_path, &error) ||
                !bvh.begin(out, source_bvh_hierarchy(skeleton), order, &error)) {
                out.close(&error);
                print_error("bvh", error);
                return kExitError;
            }
            started = true;
        }
        pose_from_frame(skeleton, f, *pose);
        const uint32_t index = frame->kind == FrameKind::Bvh ? f.frame_index : strings++;
        // Raw files have no receive times: the fit then gives nothing and --rate stands.
        if (!bvh.add(index, reader.is_capture() ? t : NAN, pose->local_rotation.data(),
                     pose->local_position.data())) {
            break;
        }
    }
    if (!started) {
        if (reader.read_failed()) {
            print_error("bvh", "reading " + file + " failed part-way: " + reader.error());
            return kExitError;
        }
        print_error("bvh", "no BVH frame" + (avatar >= 0 ? " of avatar " + std::to_string(avatar) : "") +
                               " in " + file);
        return kExitError;
    }
    const bool written = bvh.finish(args.given("--rate") ? 1.0 / rate : 0, 1.0 / rate, &error);
    if (!out.close(&error) || !written) {
        print_error("bvh", error);
        return kExitError;
    }
    const BvhExportReport& report = bvh.report();
    const char* timing =
        report.frame_time_source == BvhExportReport::FrameTime::Fitted ? "fitted"
        : report.frame_time_source == BvhExportReport::FrameTime::Given
            ? "--rate"
            : (reader.is_capture() ? "the receive times give none: 60 Hz" : "no receive times: 60 Hz");
    std::fprintf(stderr, "bvh: avatar %lld, %s, %.6f s per frame (%s)%s -> %s\n",
                 static_cast<long long>(avatar), report.describe().c_str(), report.frame_time, timing,
                 damage_summary(reader.source_stats()).c_str(), out_path.c_str());
    if (reader.read_failed()) {
        // What was read is in the file (a valid BVH); the rest is not.
        print_error("bvh", "reading " + file + " failed part-way: " + reader.error() + "; " + out_path +
                               " holds the frames before it");
        return kExitError;
    }
    return kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(bvh, "bvh",
                 "bvh FILE -o OUT.bvh [--avatar N] [--order YXZ]   one avatar's motion -> BVH file", run_bvh);

} // namespace axis::cli
