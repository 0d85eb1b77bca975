// wetbed_analysis: the analysis family (writers and diagnostics). Each model's source
// file (NAME.cpp, found by the CMake glob) defines its descriptor, `NAME_model()`; this
// file declares them and lists them in the order `wetbed plugins` shows.
#include <wetbed/plugin_sdk.hpp>

namespace wb::analysis {

// writers
wb_model_desc vtk_model();
wb_model_desc trajectory_model();
// particle diagnostics
wb_model_desc energy_model();
wb_model_desc timing_model();
wb_model_desc velocity_profiles_model();
wb_model_desc mass_flux_model();
wb_model_desc granular_temperature_model();
wb_model_desc lacey_mixing_model();
wb_model_desc bed_height_model();
wb_model_desc circulation_rate_model();
wb_model_desc collisions_model();
// gas-dependent diagnostics (read the gas part of the state view)
wb_model_desc pressure_drop_model();
wb_model_desc spout_model();
wb_model_desc grid_vtk_model();
wb_model_desc forces_model();
wb_model_desc bridges_model();
wb_model_desc force_ratio_model();

namespace {
const wb_model_desc kModels[] = {
    vtk_model(),
    trajectory_model(),
    energy_model(),
    timing_model(),
    velocity_profiles_model(),
    mass_flux_model(),
    granular_temperature_model(),
    lacey_mixing_model(),
    bed_height_model(),
    circulation_rate_model(),
    collisions_model(),
    pressure_drop_model(),
    spout_model(),
    grid_vtk_model(),
    forces_model(),
    bridges_model(),
    force_ratio_model(),
};
}  // namespace

}  // namespace wb::analysis

WB_DEFINE_PLUGIN("analysis", wb::analysis::kModels)
