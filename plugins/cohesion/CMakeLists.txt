# Liquid-bridge (capillary + viscous lubrication) laws: one header per capillary law with
# its descriptor, the shared per-pair machinery in bridge_pair.hpp, the list in plugin.cpp.
wetbed_add_plugin(wetbed_cohesion SOURCES plugin.cpp)
# The bridge loop vectorises only when the compiler may evaluate both sides of a select
# and call no libm for sqrt: no errno from sqrt (a NaN result is what the finiteness
# check reports) and no floating-point traps (nothing here enables them). Neither changes
# a computed value; without FMA contraction the AVX-512 and AVX2 clones of the loop
# (bridge_pair.hpp) compute the same values as the baseline one.
target_compile_options(wetbed_cohesion PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
