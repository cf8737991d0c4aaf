// Real Axis Neuron motion (../shared/data/axis_neuron_sample_motion.bvh, 2 rows of 354 channels)
// sent as string frames (the "0 Avatar00 ... ||\r\n" convention of the public emulators, with the
// file's own %f text) and as binary frames: both decode to the file's numbers. Skips without data.
#include "protocol/protocol_fixtures.h"
#include "support/shared_data.h"

#include <cstdlib>
#include <doctest/doctest.h>
#include <sstream>

using namespace axis;
using namespace axis::test;

namespace {

// The MOTION rows as the file's text tokens.
std::vector<std::vector<std::string>> motion_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    size_t at = text.find("Frame Time:");
    if (at == std::string::npos) {
        return rows;
    }
    at = text.find('\n', at);
    std::istringstream in(text.substr(at + 1));
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::vector<std::string> row;
        std::string tok;
        while (fields >> tok) {
            row.push_back(tok);
        }
        if (!row.empty()) {
            rows.push_back(row);
        }
    }
    return rows;
}

} // namespace

TEST_CASE("real Axis Neuron motion rows as string and binary frames (skips without ../shared)" *
          doctest::skip(
              axis::test::shared_data_absent("real Axis Neuron motion rows as string and binary frames"))) {
    std::string dir = shared_data_dir();
    if (dir.empty()) {
        MESSAGE("../shared/data not found: skipping");
        return;
    }
    std::string text;
    REQUIRE(read_text_file(dir + "axis_neuron_sample_motion.bvh", text));
    auto rows = motion_rows(text);
    REQUIRE(rows.size() == 2);
    Bytes stream;
    std::vector<std::vector<float>> expect;
    for (size_t r = 0; r < rows.size(); ++r) {
        REQUIRE(rows[r].size() == 354);
        std::string frame = std::to_string(r) + " Avatar00";
        std::vector<float> values;
        for (const std::string& tok : rows[r]) {
            frame += ' ';
            frame += tok;
            values.push_back(std::strtof(tok.c_str(), nullptr));
        }
        frame += " ||\r\n";
        append(stream, frame);
        expect.push_back(values);
        // The same row as an Axis Neuron binary frame (generation B, 1.1.0.0).
        BvhFrame b;
        b.version = kVersionAxisNeuron;
        b.with_disp = true;
        b.avatar_index = uint32_t(r);
        b.avatar_name.assign("Avatar00");
        b.data_count = 354;
        std::copy(values.begin(), values.end(), b.values.begin());
        append(stream, encode(b));
        expect.push_back(values);
    }
    for (size_t chunk : {size_t(1), size_t(512), stream.size()}) {
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        REQUIRE(out.frames.size() == 4);
        CHECK(out.stats.bytes_skipped == 0);
        for (size_t i = 0; i < 4; ++i) {
            CAPTURE(i);
            AnyFrame f;
            RawFrame raw{out.kinds[i], out.frames[i].data(), out.frames[i].size()};
            REQUIRE(decode(raw, f));
            CHECK(f.kind == (i % 2 == 0 ? FrameKind::BvhString : FrameKind::Bvh));
            CHECK(f.bvh.avatar_index == i / 2);
            CHECK(f.avatar_name() == "Avatar00");
            CHECK(f.bvh.data_count == 354);
            CHECK(f.bvh.with_disp);
            CHECK(std::memcmp(f.bvh.values.data(), expect[i].data(), 354 * 4) == 0);
            CHECK(f.bvh.position(0).y == expect[i][1]); // Hips height, cm
            CHECK(f.bvh.euler(1).x == expect[i][9]);    // RightUpLeg Yrotation
        }
    }
}
