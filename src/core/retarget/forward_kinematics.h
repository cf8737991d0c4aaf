// The one forward-kinematics pass of the core. The source pose (SourcePose, metres), the
// simulator's Axis-space pose (SkeletonPose, cm) and the target rig (TargetPose) each store their
// transforms their own way; all of them chain them with compose_chain(), so the parents-first walk
// and the composition rule exist once. Header-only templates, inlined into each caller: no
// allocation, no indirect call.
#pragma once

#include "bone_transform.h"

#include <cstddef>

namespace axis {

// Joints 0..count-1 in index order: the processing order of a skeleton whose parents come before
// their children (both bone tables).
struct IndexOrder {
    int count;
    struct iterator {
        int i;
        int operator*() const { return i; }
        iterator& operator++() {
            ++i;
            return *this;
        }
        bool operator!=(const iterator& o) const { return i != o.i; }
    };
    iterator begin() const { return {0}; }
    iterator end() const { return {count}; }
};

// A transform store is what compose_chain() reads and writes through: rotation(j) and position(j)
// return references, scale(j) a value, set_scale(j, s) stores one.

// Two parallel arrays of rotations and positions (the Axis skeletons, whose bones never scale):
// scale 1 everywhere. Quat and Vec are const for the local side.
template <class Quat, class Vec> struct SplitTransforms {
    Quat* rotations;
    Vec* positions;
    Quat& rotation(int j) const { return rotations[j]; }
    Vec& position(int j) const { return positions[j]; }
    glm::vec3 scale(int) const { return glm::vec3(1); }
    void set_scale(int, const glm::vec3&) const {}
};

// One array of BoneTransforms (the target rig). T is const for the local side.
template <class T> struct PackedTransforms {
    T* transforms;
    auto& rotation(int j) const { return transforms[j].rotation; }
    auto& position(int j) const { return transforms[j].position; }
    glm::vec3 scale(int j) const { return transforms[j].scale; }
    void set_scale(int j, const glm::vec3& s) const { transforms[j].scale = s; }
};

// global(j) = compose(global(parent), local(j)), or local(j) for a root (parents[j] < 0), for each
// j of `order`, which must list every parent before its children. Written component by component
// through references rather than as whole compose() values: the same result bit for bit, and
// about a quarter faster on the 59-joint source pose (fewer register spills).
template <class Order, class Parents, class Local, class Global>
inline void compose_chain(const Order& order, const Parents& parents, const Local& local,
                          const Global& global) {
    for (int j : order) {
        const int p = parents[size_t(j)];
        if (p < 0) {
            global.rotation(j) = local.rotation(j);
            global.position(j) = local.position(j);
            global.set_scale(j, local.scale(j));
        } else {
            const glm::quat& parent_rotation = global.rotation(p);
            global.rotation(j) = parent_rotation * local.rotation(j);
            global.position(j) =
                compose_position(parent_rotation, global.position(p), global.scale(p), local.position(j));
            global.set_scale(j, global.scale(p) * local.scale(j));
        }
    }
}

} // namespace axis
