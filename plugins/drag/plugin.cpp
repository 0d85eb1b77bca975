// wetbed_drag: the drag-closure family. Each closure's header holds the closure and its
// complete descriptor (stage, name, version, doc with formula and source); this file is
// the list the library exports, in the order `wetbed plugins` lists them.
//
// Every closure returns f_hat = F_d/(3 pi mu d eps W) from (eps, Re) with the common
// Re = rho_g eps d W / mu (docs/closures.md); the kernel forms K = 3 pi mu d eps f_hat and
// beta = 18 mu eps phi f_hat / d^2. All are finite for eps in (0, 1] and Re >= 0.
#include "beetstra.hpp"
#include "beetstra_tang2017_as_printed.hpp"
#include "di_felice.hpp"
#include "ergun.hpp"
#include "gidaspow.hpp"
#include "koch_hill.hpp"
#include "schiller_naumann.hpp"
#include "stokes.hpp"
#include "tenneti.hpp"
#include "wen_yu.hpp"

namespace wb::drag {
namespace {

const wb_model_desc kModels[] = {
    kBeetstraModel,        kBeetstraTang2017AsPrintedModel,
    kKochHillModel,        kGidaspowModel,
    kWenYuModel,           kErgunModel,
    kDiFeliceModel,        kTennetiModel,
    kSchillerNaumannModel, kStokesModel,
};

}  // namespace
}  // namespace wb::drag

WB_DEFINE_PLUGIN("drag", wb::drag::kModels)
