// Which body parts of a Perception Neuron Studio suit carry a sensor. Axis Studio measures those
// and synthesises the rest, flagging them "lost" in every Calc frame (docs/protocol.md §4.2).
#pragma once

namespace axis {

// True for the 17 body-sensor parts of the Axis Studio skeleton (docs/protocol.md §5.1): Hips,
// Spine2, Head, both shoulders, arms, forearms, hands, up-legs, legs and feet. Fingers (no
// gloves), Spine, Spine1, Neck and Neck1 have none.
bool has_body_sensor(int axis_studio_bone);

} // namespace axis
