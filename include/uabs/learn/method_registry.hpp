#pragma once
/// \file method_registry.hpp
/// The registry of methods: a method is one file (src/learn/<name>.cpp, defining a
/// function `MethodInfo <name>Method()`) plus one registration line in
/// src/learn/methods.def. Everything that lists, builds, sorts or plots methods asks
/// this registry: configuration checks, `uabs experiment`, `uabs serve`, the plot script
/// (through the run folder's methods.json). A method's own settings reach it through its
/// entry: the configuration sections it names in `settings`.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uabs/learn/method.hpp"

namespace uabs::learn {

struct MethodInfo {
  std::string name;    ///< the name in configurations and run folders ("comps")
  std::string label;   ///< for figures ("CoMPS (meta-RL)")
  std::string colour;  ///< a matplotlib colour for figures ("tab:red")
  bool learns = false;  ///< a learner (theta_i^0, checkpoints, `uabs serve`), or a reference policy
  /// The configuration sections it reads, handed to it as MethodSetup::settings
  /// ({"reinforce", "comps"}; none for a reference policy).
  std::vector<std::string> settings;
  std::function<std::unique_ptr<Method>(const MethodSetup&)> make;
};

/// Every registered method, in registration order.
const std::vector<MethodInfo>& methodRegistry();
/// The method called `name`, or null.
const MethodInfo* findMethod(const std::string& name);
/// "conventional, transfer, ...": the registered names (for messages).
std::string methodNames();
/// True when `name` is a registered learner.
bool isLearner(const std::string& name);
/// Builds setup.method; throws ConfigError for an unknown name.
std::unique_ptr<Method> makeMethod(const MethodSetup& setup);

}  // namespace uabs::learn
