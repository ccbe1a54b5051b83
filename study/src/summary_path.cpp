#include "coop/study/summary_path.hpp"

#include "coop/study/sweep.hpp"

namespace coop::study {

const nlohmann::ordered_json* findInSummary(const nlohmann::ordered_json& summary,
                                            const std::string& path) {
  const std::vector<KeyStep> steps = parseKeyPath(path);
  if (steps.empty()) return nullptr;
  const nlohmann::ordered_json* node = &summary;
  for (const KeyStep& step : steps) {
    if (step.name.empty()) {
      if (!node->is_array() || step.index >= node->size()) return nullptr;
      node = &(*node)[step.index];
    } else if (node->is_object()) {
      const auto it = node->find(step.name);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array()) {
      const nlohmann::ordered_json* named = nullptr;
      for (const auto& entry : *node)
        if (entry.is_object() && entry.contains("name") && entry["name"] == step.name)
          named = &entry;
      if (!named) return nullptr;
      node = named;
    } else {
      return nullptr;
    }
  }
  return node;
}

}  // namespace coop::study
