// The comparison every property setter starts with: setting a property to the value it has must
// do nothing (emit no `changed`, restart no receiver, rebuild no retargeter), so each setter runs
// its side effects only when this says the value changed.
#pragma once

#include <utility>

namespace axis_godot {

// Stores p_value in r_member and returns true, or returns false when r_member already equals it.
template <typename T, typename V> bool assign_changed(T& r_member, V&& p_value) {
    if (r_member == p_value) {
        return false;
    }
    r_member = std::forward<V>(p_value);
    return true;
}

} // namespace axis_godot
