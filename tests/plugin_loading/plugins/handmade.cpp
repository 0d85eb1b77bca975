// Deliberately broken (or deliberately odd) plugin libraries for the loader tests,
// written against plugin_abi.h by hand so that each can get one thing wrong. One source,
// compiled once per variant (WB_TEST_VARIANT_*): see ../CMakeLists.txt for the list.
// None of them is ever put in a folder that a normal run searches.
#include <wetbed/plugin_abi.h>

#include <boost/dll/alias.hpp>

#include <cmath>
#include <cstdlib>

#ifdef WB_TEST_CONSTRUCTOR_MARKER
#include <cstdio>
// Code that runs when the library is opened, before the host reads a byte of it: it
// leaves the file that WBT_MARKER_FILE names, so a test can tell whether it ever was.
__attribute__((constructor)) static void wbt_leave_marker() {
  if (const char *p = std::getenv("WBT_MARKER_FILE"))
    if (std::FILE *f = std::fopen(p, "w")) std::fclose(f);
}
#endif

namespace {

struct Dummy {
  double k;
};

int dummy_create(const char *, const wb_host *, void **self, wb_error *) {
  *self = new Dummy{1.0};
  return 0;
}
void dummy_destroy(void *self) { delete static_cast<Dummy *>(self); }
int dummy_compute(void *, wb_pair_batch *, wb_error *) { return 0; }

#ifndef WB_TEST_MODEL_NAME
#define WB_TEST_MODEL_NAME "handmade_model"
#endif
#ifndef WB_TEST_FAMILY
#define WB_TEST_FAMILY "handmade"
#endif

// The parameter table: valid unless a WB_TEST_PARAMS_* variant breaks it.
const wb_param kParams[] = {
    {"k", WB_PARAM_NUMBER, "N/m", 0.0, HUGE_VAL, 1, 0, 0,
#if defined(WB_TEST_PARAMS_DEFAULT_OUT_OF_RANGE)
     "-5",  // below the exclusive lower bound 0
#elif defined(WB_TEST_PARAMS_BAD_JSON)
     "1e3 N/m",  // not JSON
#else
     "1000",
#endif
     nullptr, "stiffness"},
#if defined(WB_TEST_PARAMS_DUPLICATE_NAME)
    {"k", WB_PARAM_NUMBER, "N/m", 0.0, HUGE_VAL, 0, 0, 0, "1", nullptr, "again"},
#endif
#if defined(WB_TEST_PARAMS_BAD_CHOICE)
    {"mode", WB_PARAM_STRING, "", 0, 0, 0, 0, 0, "\"quadratic\"", "linear|hertz", "mode"},
#endif
};

wb_model_desc make_model(const char *name) {
  wb_model_desc d{};
  d.stage = WB_STAGE_CONTACT_NORMAL;
  d.name = name;
  d.version = "0.0.1";
  d.doc = "test model: no force";
  d.params = kParams;
  d.n_params = sizeof kParams / sizeof kParams[0];
  d.create = &dummy_create;
  d.destroy = &dummy_destroy;
  d.compute_pairs = &dummy_compute;
#if defined(WB_TEST_DESC_NO_COMPUTE)
  d.compute_pairs = nullptr;
#endif
#if defined(WB_TEST_DESC_BAD_STAGE)
  d.stage = static_cast<wb_stage>(7);
#endif
#if defined(WB_TEST_DESC_NO_VERSION)
  d.version = "";
#endif
  return d;
}

const wb_model_desc kModels[] = {
    make_model(WB_TEST_MODEL_NAME),
#ifdef WB_TEST_SECOND_MODEL
    make_model(WB_TEST_SECOND_MODEL),
#endif
};

const wb_plugin_desc kDesc = {
    WB_ABI_MAJOR,
#if defined(WB_TEST_DESC_ABI_MISMATCH)
    WB_ABI_MINOR + 1,  // differs from the stamp
#else
    WB_ABI_MINOR,
#endif
    WB_TEST_FAMILY,
    kModels,
    sizeof kModels / sizeof kModels[0],
#if defined(WB_TEST_DESC_SIZE_ZERO)
    0  // no stride: refused
#else
    sizeof(wb_model_desc)
#endif
};

}  // namespace

extern "C" const wb_plugin_desc *wb_test_entry() {
#if defined(WB_TEST_ENTRY_NULL)
  return nullptr;
#elif defined(WB_TEST_ENTRY_ABORTS)
  // must never run: the stamp of this variant is refused first
  std::abort();
#else
  return &kDesc;
#endif
}

extern "C" const wb_abi_stamp wb_test_stamp = {
#if defined(WB_TEST_STAMP_MAJOR)
    WB_ABI_MAJOR + 1, WB_ABI_MINOR, WB_BUILD_FINGERPRINT
#elif defined(WB_TEST_STAMP_MINOR)
    WB_ABI_MAJOR, WB_ABI_MINOR + 1, WB_BUILD_FINGERPRINT
#elif defined(WB_TEST_STAMP_FINGERPRINT)
    WB_ABI_MAJOR, WB_ABI_MINOR, "arch=fake;ptr=8;endian=le;double=8|compiler=gcc-0;glibcxx11abi=1"
#elif defined(WB_TEST_STAMP_SOFT_FINGERPRINT)
    WB_ABI_MAJOR, WB_ABI_MINOR,
    "arch=" WB_FP_ARCH ";ptr=" WB_STR_(__SIZEOF_POINTER__) ";endian=" WB_FP_ENDIAN ";double=" WB_STR_(
        __SIZEOF_DOUBLE__) "|compiler=othercc-99;glibcxx11abi=1"
#else
    WB_ABI_MAJOR, WB_ABI_MINOR, WB_BUILD_FINGERPRINT
#endif
};

#if defined(WB_TEST_WRONG_ALIAS)
BOOST_DLL_ALIAS_SECTIONED(wb_test_entry, wrong_name, wetbed)
#else
BOOST_DLL_ALIAS_SECTIONED(wb_test_entry, wetbed_plugin_entry, wetbed)
#endif
BOOST_DLL_ALIAS_SECTIONED(wb_test_stamp, wetbed_abi_stamp, wetbed)
