#include "tandem/runtime/component.hpp"

namespace tandem::runtime {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

void ComponentRegistry::add(const std::string& kind, ComponentFactory factory) {
  if (!factories_.emplace(kind, std::move(factory)).second) {
    throw RunError("component kind '" + kind + "' is registered twice");
  }
}

std::unique_ptr<Component> ComponentRegistry::make(const ComponentContext& ctx) const {
  auto it = factories_.find(ctx.kind);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& [k, f] : factories_) known += (known.empty() ? "" : ", ") + k;
    throw RunError("component " + ctx.name + ": unknown kind '" + ctx.kind + "' (registered: " + known + ")");
  }
  return it->second(ctx);
}

std::vector<std::string> ComponentRegistry::kinds() const {
  std::vector<std::string> v;
  for (const auto& [k, f] : factories_) v.push_back(k);
  return v;
}

}  // namespace tandem::runtime
