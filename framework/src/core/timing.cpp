#include <wetbed/kernel/timing.hpp>

namespace wetbed {

int Timers::add(const std::string &name) {
  for (std::size_t k = 0; k < entries_.size(); ++k)
    if (entries_[k].name == name) return static_cast<int>(k);
  entries_.push_back(Entry{name, 0, 0, 0.0});
  return static_cast<int>(entries_.size() - 1);
}

double Timers::total_seconds() const {
  double s = 0;
  for (const auto &e : entries_) s += e.seconds;
  return s;
}

nlohmann::json Timers::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  const double total = total_seconds();
  for (const auto &e : entries_) {
    j[e.name] = {{"calls", e.calls},
                 {"items", e.items},
                 {"seconds", e.seconds},
                 {"share", total > 0 ? e.seconds / total : 0.0},
                 {"ns_per_item", e.items ? 1e9 * e.seconds / static_cast<double>(e.items) : 0.0}};
  }
  return j;
}

void Timers::fill_views(std::vector<wb_stage_timing> &out) const {
  out.resize(entries_.size());
  for (std::size_t k = 0; k < entries_.size(); ++k)
    out[k] =
        wb_stage_timing{entries_[k].name.c_str(), entries_[k].calls, entries_[k].items, entries_[k].seconds};
}

}  // namespace wetbed
