// The association-rule registry: the list in associations.def, looked up by name.

#include "uabs/env/association.hpp"
#include "uabs/core/registry.hpp"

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

const AssociationRule* findAssociation(std::string_view name) { return findByName(associationRegistry(), name); }

std::string associationNames() { return namesOf(associationRegistry()); }

}  // namespace uabs::env
