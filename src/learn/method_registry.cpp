// The method registry: the list in methods.def, looked up by name.

#include "uabs/learn/method_registry.hpp"

#include "uabs/core/error.hpp"
#include "uabs/core/registry.hpp"

namespace uabs::learn {

#define UABS_METHOD(f) MethodInfo f();
#include "methods.def"
#undef UABS_METHOD

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> all{
#define UABS_METHOD(f) f(),
#include "methods.def"
#undef UABS_METHOD
  };
  return all;
}

const MethodInfo* findMethod(const std::string& name) { return findByName(methodRegistry(), name); }

std::string methodNames() { return namesOf(methodRegistry()); }

bool isLearner(const std::string& name) {
  const MethodInfo* m = findMethod(name);
  return m != nullptr && m->learns;
}

std::unique_ptr<Method> makeMethod(const MethodSetup& setup) {
  const MethodInfo* m = findMethod(setup.method);
  if (m == nullptr) throw ConfigError("", "method", "unknown method \"" + setup.method + "\" (one of: " + methodNames() + ")");
  return m->make(setup);
}

}  // namespace uabs::learn
