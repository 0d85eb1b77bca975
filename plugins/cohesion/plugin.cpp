// wetbed_cohesion: the liquid-bridge family (cohesion stage). Each model is one capillary
// law wrapped in the shared per-pair machinery of bridge_pair.hpp (radius convention, gap
// clamp, rupture, implicit viscous lubrication); the law's header holds its complete
// descriptor (the shared parameter table, knobs and doc tail in bridge_params.hpp). This
// file is the list the library exports, in the order `wetbed plugins` lists them.
#include "capillary_rabinovich.hpp"
#include "capillary_soulie.hpp"
#include "capillary_weigert.hpp"
#include "capillary_willett.hpp"

namespace wb::cohesion {
namespace {

const wb_model_desc kModels[] = {
    kRabinovichModel, kWillettModel, kWillettRegressionModel, kLambertModel, kSoulieModel, kWeigertModel,
};

}  // namespace
}  // namespace wb::cohesion

WB_DEFINE_PLUGIN("cohesion", wb::cohesion::kModels)
