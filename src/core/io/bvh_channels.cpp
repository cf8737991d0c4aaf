#include "bvh_channels.h"

namespace axis {

namespace {

constexpr const char* kNames[] = {"Xposition", "Yposition", "Zposition",
                                  "Xrotation", "Yrotation", "Zrotation"};

char lower(char c) {
    return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c;
}

bool is_rotation(BvhChannel c) {
    return c >= BvhChannel::Xrotation;
}

} // namespace

const char* channel_name(BvhChannel c) {
    return kNames[int(c)];
}

bool parse_channel_name(std::string_view text, BvhChannel& out) {
    for (int i = 0; i < 6; ++i) {
        std::string_view name = kNames[i];
        bool same = text.size() == name.size();
        for (size_t k = 0; same && k < name.size(); ++k) {
            same = lower(text[k]) == lower(name[k]);
        }
        if (same) {
            out = BvhChannel(i);
            return true;
        }
    }
    return false;
}

std::vector<BvhChannel> axis_joint_channels(bool with_position, RotationOrder order) {
    std::vector<BvhChannel> channels;
    if (with_position) {
        channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
    }
    for (char axis : to_string(order)) {
        channels.push_back(BvhChannel(int(BvhChannel::Xrotation) + (axis - 'X')));
    }
    return channels;
}

bool parse_axis_joint_channels(const std::vector<BvhChannel>& channels, bool& with_position,
                               RotationOrder& order) {
    if (channels.size() == 6) {
        if (channels[0] != BvhChannel::Xposition || channels[1] != BvhChannel::Yposition ||
            channels[2] != BvhChannel::Zposition) {
            return false;
        }
        with_position = true;
    } else if (channels.size() == 3) {
        with_position = false;
    } else {
        return false;
    }
    for (size_t k = channels.size() - 3; k < channels.size(); ++k) {
        if (!is_rotation(channels[k])) {
            return false;
        }
    }
    return rotation_channel_order(channels, order);
}

bool rotation_channel_order(const std::vector<BvhChannel>& channels, RotationOrder& order) {
    char axes[3];
    int n = 0;
    for (BvhChannel c : channels) {
        if (is_rotation(c)) {
            if (n < 3) {
                axes[n] = char('X' + (int(c) - int(BvhChannel::Xrotation)));
            }
            ++n;
        }
    }
    if (n != 3) {
        return false;
    }
    auto parsed = parse_rotation_order(std::string_view(axes, 3));
    if (!parsed) {
        return false;
    }
    order = *parsed;
    return true;
}

} // namespace axis
