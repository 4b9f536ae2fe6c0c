#pragma once
// Internal: a reference policy as a method - the episode loop with a fixed actor that
// learns nothing.

#include "uabs/learn/method_registry.hpp"

namespace uabs::learn {

template <class A>
class ReferenceMethod final : public Method {
 public:
  using Method::Method;
  std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd*, bool) const override { return std::make_unique<A>(); }

 protected:
  env::Actor& actor() override { return actor_; }

 private:
  A actor_;
};

/// The registry entry of a reference policy acted by A.
template <class A>
MethodInfo referenceMethod(std::string name, std::string label, std::string colour) {
  return {std::move(name), std::move(label), std::move(colour), false, {},
          [](const MethodSetup& s) { return std::make_unique<ReferenceMethod<A>>(s); }};
}

}  // namespace uabs::learn
