// BVH motion files (Axis Studio / Axis Neuron exports and generic ones): read, write, round-trip.
#pragma once

#include "bvh_channels.h"

#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

struct BvhJoint {
    std::string name;
    int parent = -1;     // index into BvhFile::joints
    glm::vec3 offset{0}; // file units (cm for Axis files)
    std::vector<BvhChannel> channels;
    bool has_end_site = false;
    glm::vec3 end_site{0};
};

struct BvhFile {
    std::vector<BvhJoint> joints; // in file (depth-first) order
    double frame_time = 0;        // seconds
    int frame_count = 0;
    std::vector<float> motion; // frame_count rows of channel_count() values, row-major

    int channel_count() const;
    const float* frame(int i) const { return motion.data() + size_t(i) * size_t(channel_count()); }
    int find_joint(std::string_view name) const;
};

// Parse BVH text. False with a message naming the line for malformed input.
bool parse_bvh(std::string_view text, BvhFile& out, std::string* error = nullptr);
bool read_bvh_file(const std::string& path, BvhFile& out, std::string* error = nullptr);
// Writes values with the shortest decimals that read back to the same floats, so that
// parse_bvh(write_bvh(f)) == f bit for bit when f's joints are in depth-first order (as parse_bvh
// returns them); otherwise the joints are written depth-first with their motion columns moved along.
std::string write_bvh(const BvhFile& file);
bool write_bvh_file(const std::string& path, const BvhFile& file, std::string* error = nullptr);

// The pieces of write_bvh, for writers that stream the motion (BvhMotionWriter): the hierarchy
// and the MOTION line; it returns, per written column, the channel index in `file`'s joint order.
std::vector<int> append_bvh_hierarchy(std::string& s, const BvhFile& file);
// One motion row (`row` in `file`'s channel order, the columns append_bvh_hierarchy returned).
void append_bvh_row(std::string& s, const float* row, const std::vector<int>& columns);
// The Frame Time value: the shortest decimal that reads back as the same double.
void append_bvh_frame_time(std::string& s, double frame_time);

} // namespace axis
