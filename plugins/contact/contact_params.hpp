// Parameter doc texts that several contact laws' tables share (the tensile clip of the
// normal laws, the wall-friction override of the tangential and rolling laws).
#pragma once

namespace wb::contact {

inline constexpr const char *kTensileClipDoc =
    "true: fn = max(fn, 0), the dashpot never pulls (effective restitution above the "
    "input, e.g. 0.2 -> ~0.32); false: input restitution exact, the dashpot pulls at the "
    "end of the contact.";

inline constexpr const char *kWallFrictionDoc =
    "friction against walls; null: same as friction. A wall's own friction in the scene "
    "overrides it";

}  // namespace wb::contact
