// The association-rule registry: the list in associations.def, looked up by name.

#include "uabs/env/association.hpp"

namespace uabs::env {

#define UABS_ASSOCIATION(f) AssociationRule f();
#include "associations.def"
#undef UABS_ASSOCIATION

const std::vector<AssociationRule>& associationRegistry() {
  static const std::vector<AssociationRule> all{
#define UABS_ASSOCIATION(f) f(),
#include "associations.def"
#undef UABS_ASSOCIATION
  };
  return all;
}

const AssociationRule* findAssociation(std::string_view name) {
  for (const auto& r : associationRegistry())
    if (r.name == name) return &r;
  return nullptr;
}

std::string associationNames() {
  std::string s;
  for (const auto& r : associationRegistry()) s += (s.empty() ? "" : ", ") + r.name;
  return s;
}

}  // namespace uabs::env
