// axis-mocap bvh: the BVH frames of one avatar of a capture (or raw stream) file, written as a
// BVH motion file on the Axis skeleton the stream used.
#include "command.h"
#include "net_cli.h"

#include "core/io/bvh_file.h"
#include "core/record/take_recorder.h"
#include "core/retarget/axis_space.h"
#include "core/retarget/source_pose.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace axis::cli {

namespace {

int usage() {
    std::fprintf(
        stderr,
        "usage: axis-mocap bvh FILE -o OUT.bvh [--avatar N] [--order YXZ] [--skeleton studio|neuron]\n"
        "                      [--rate HZ]\n"
        "  FILE is a capture (.axcap) or raw stream file. Without --avatar, the first avatar\n"
        "  with a BVH frame. Joint offsets come from the stream when its frames carry\n"
        "  displacement, else from the standard skeleton. Frames missing from the stream\n"
        "  (frame_index gaps) repeat the previous pose, so the file keeps the stream's timing.\n"
        "  --rate: frame rate when FILE has no receive times (raw files); default 60.\n");
    return 2;
}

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
    SkeletonKind kind = SkeletonKind::AxisStudio;
    double rate = 60;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-o" && i + 1 < argc) {
            out_path = argv[++i];
        } else if (a == "--avatar" && i + 1 < argc) {
            char* end = nullptr;
            avatar = std::strtoll(argv[++i], &end, 10);
            if (*end != '\0' || avatar < 0) {
                return usage();
            }
        } else if (a == "--order" && i + 1 < argc) {
            auto o = parse_rotation_order(argv[++i]);
            if (!o) {
                return usage();
            }
            order = *o;
        } else if (a == "--skeleton" && i + 1 < argc) {
            const std::string k = argv[++i];
            if (k != "studio" && k != "neuron") {
                return usage();
            }
            kind = k == "neuron" ? SkeletonKind::AxisNeuron : SkeletonKind::AxisStudio;
        } else if (a == "--rate" && i + 1 < argc) {
            rate = std::atof(argv[++i]);
            if (!(rate > 0 && rate <= 10000)) {
                return usage();
            }
        } else if (file.empty() && (a == "-" || a[0] != '-')) {
            file = a;
        } else {
            return usage();
        }
    }
    if (file.empty() || out_path.empty()) {
        return usage();
    }
    FileFrameReader reader;
    std::string error;
    if (!reader.open(file, &error)) {
        std::fprintf(stderr, "axis-mocap bvh: %s\n", error.c_str());
        return 1;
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
        std::fprintf(stderr, "axis-mocap bvh: reading %s failed part-way\n", file.c_str());
        return 1;
    }
    if (!started || frames == 0) {
        std::fprintf(stderr, "axis-mocap bvh: no BVH frame%s in %s\n",
                     avatar >= 0 ? (" of avatar " + std::to_string(avatar)).c_str() : "", file.c_str());
        return 1;
    }
    BvhFile out;
    const double frame_time = reader.is_capture() ? 0 : 1.0 / rate; // captures: the mean interval
    if (!take.to_bvh(out, frame_time, &error) || !write_bvh_file(out_path, out, &error)) {
        std::fprintf(stderr, "axis-mocap bvh: %s\n", error.c_str());
        return 1;
    }
    std::fprintf(stderr, "bvh: avatar %lld, %llu frames (%llu missing filled), %.6f s per frame -> %s\n",
                 static_cast<long long>(avatar), static_cast<unsigned long long>(frames + filled),
                 static_cast<unsigned long long>(filled), out.frame_time, out_path.c_str());
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(bvh, "bvh",
                 "bvh FILE -o OUT.bvh [--avatar N] [--order YXZ]   one avatar's motion -> BVH file", run_bvh);

} // namespace axis::cli
