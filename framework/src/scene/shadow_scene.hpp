// effects.shadow in a scene (scene_resolve.cpp calls these): validation with JSON paths
// and the resolved form. The runtime side is shadow.hpp.
#pragma once

#include "scene/scene_check.hpp"

#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/scene.hpp>

#include <functional>
#include <optional>
#include <string>

namespace wetbed::detail {

// The resolver's model(): a model entry {"model": NAME, params...} of a stage, validated
// by its plugin's schema (issues recorded; nullopt when invalid).
using ModelResolver = std::function<std::optional<ModelChoice>(const json *, const std::string &, wb_stage)>;

// effects.shadow = {"drag": [MODEL, ...], "cohesion": [MODEL, ...], "start": s, "every": s,
//                   "eps_bins": B, "re_bins": B, "gap_bins": B, "volume_bins": B}
// with B = [edge, edge, ...] (ascending) or {"n": N, "lo": x, "hi": y, "spacing":
// "linear"|"log"}. `driving_drag` / `driving_cohesion`: whether effects.drag /
// effects.cohesion are given (a shadow needs the closure it is compared with).
std::optional<ShadowScene> resolve_shadow(const Obj &effects, Checker &c, const ModelResolver &model,
                                          bool driving_drag, bool driving_cohesion);
json shadow_json(const ShadowScene &s);

}  // namespace wetbed::detail
