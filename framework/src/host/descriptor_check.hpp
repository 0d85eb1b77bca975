// Steps (b) and (c) of loading a plugin (registry.cpp): what the plugin hands the host is
// checked before any model is used: its ABI stamp, its table, each model's descriptor.
#pragma once

#include <wetbed/plugin_abi.h>

#include <memory>
#include <string>
#include <vector>

namespace wetbed::host {

// "" when a library with this ABI stamp may be used by this host, else the reason (ABI
// major, a newer minor, the hard part of the build fingerprint). A difference in the
// informational part of the fingerprint is only a warning naming `file`.
std::string check_stamp(const wb_abi_stamp &stamp, const std::string &file);

// "" when the entry point's table (null: the entry returned none) agrees with the stamp,
// names its family, declares models and states a model descriptor size this host reads.
std::string check_plugin_desc(const wb_plugin_desc *desc, const wb_abi_stamp &stamp);

// "" when every model descriptor (the host's copies, in the table's order) is complete
// and consistent and no name is used twice, else the reason for the first bad one.
std::string check_models(const std::vector<std::shared_ptr<const wb_model_desc>> &models);

}  // namespace wetbed::host
