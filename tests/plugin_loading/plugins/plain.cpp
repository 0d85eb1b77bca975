// A plain shared library with no "wetbed" section: the loader must refuse it without
// calling anything in it.
#include <cstdlib>

extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 42; }
