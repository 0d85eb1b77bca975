// wetbed_contact: the contact-law family (normal, tangential and rolling laws).
// Each law lives in its own header, named by role; this file only holds the parameter
// tables and the descriptor table.
#include "normal_linear_spring_dashpot.hpp"
#include "tangential_coulomb_history.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <cmath>

namespace {

using wb::sdk::flag;
using wb::sdk::number;
constexpr double kInf = HUGE_VAL;

constexpr const char *kTensileClipDoc =
    "true: fn = max(fn, 0), the dashpot never pulls (effective restitution above the "
    "input, e.g. 0.2 -> ~0.32); false: input restitution exact, the dashpot pulls at the "
    "end of the contact.";

const wb_param kLinearSpringDashpotParams[] = {
    number("k", "N/m", 0, kInf, nullptr, "normal spring stiffness", true),
    number("restitution", "1", 0, 1, nullptr,
           "normal coefficient of restitution e of a binary collision (exact without the "
           "tensile clip); sets the dashpot via zeta = -ln e / sqrt(pi^2 + ln^2 e)",
           true),
    flag("tensile_clip", "true", kTensileClipDoc),
};

const wb_param kCoulombHistoryParams[] = {
    number("k", "N/m", 0, kInf, nullptr,
           "tangential spring stiffness (2/7 of the normal one matches the normal and "
           "tangential periods of solid spheres)",
           true),
    number("friction", "1", 0, kInf, nullptr,
           "Coulomb sliding friction coefficient between particles"),
    number("wall_friction", "1", 0, kInf, "null",
           "Coulomb friction against walls; null: same as friction. A wall's own "
           "friction in the scene overrides it"),
    number("damping_ratio", "1", 0, kInf, "0",
           "tangential dashpot eta_t = 2 damping_ratio sqrt(k m_eff); 0: no dashpot"),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<wb::contact::LinearSpringDashpot>(
        WB_STAGE_CONTACT_NORMAL, "linear_spring_dashpot", "1.0.0",
        wb::contact::kLinearSpringDashpotDoc, kLinearSpringDashpotParams),
    wb::sdk::pair_model<wb::contact::CoulombHistory>(
        WB_STAGE_CONTACT_TANGENTIAL, "coulomb_history", "1.0.0",
        wb::contact::kCoulombHistoryDoc, kCoulombHistoryParams, 0,
        wb::contact::CoulombHistory::kSlots),
};

}  // namespace

WB_DEFINE_PLUGIN("contact", kModels)
