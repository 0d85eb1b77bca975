// Tenneti, Garg & Subramaniam (2011), Int. J. Multiphase Flow 37:1072, particle-resolved
// DNS fit for 0.1 <= phi <= 0.5, 0.01 <= Re <= 300, common Re = rho eps d W / mu:
//   f_hat = (1 + 0.15 Re^0.687)/eps^3 + 5.81 phi/eps^3 + 0.48 phi^(1/3)/eps^4
//         + phi^3 Re (0.95 + 0.61 phi^3/eps^2)
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

struct Tenneti {
  static constexpr const char *name = "tenneti";
  static double f_hat(double eps, double re) {
    const double phi = 1 - eps;
    const double e3 = eps * eps * eps;
    return (1 + 0.15 * std::pow(re, 0.687)) / e3 + 5.81 * phi / e3 + 0.48 * std::cbrt(phi) / (e3 * eps) +
           phi * phi * phi * re * (0.95 + 0.61 * phi * phi * phi / (eps * eps));
  }
};

inline constexpr const char *kTennetiDoc =
    "Tenneti, Garg & Subramaniam (2011): f_hat = (1 + 0.15 Re^0.687)/eps^3 + 5.81 "
    "phi/eps^3 + 0.48 phi^(1/3)/eps^4 + phi^3 Re (0.95 + 0.61 phi^3/eps^2). Fitted for "
    "0.1 <= phi <= 0.5, 0.01 <= Re <= 300.";

inline constexpr wb_model_desc kTennetiModel =
    wb::sdk::particle_model<ClosureModel<Tenneti>>(WB_STAGE_DRAG, Tenneti::name, "1.0.0", kTennetiDoc);

}  // namespace wb::drag
