// The reference policies of actors.hpp (hover, random, greedy) as methods.

#include "reference_method.hpp"
#include "uabs/learn/actors.hpp"

namespace uabs::learn {

MethodInfo hoverMethod() { return referenceMethod<HoverActor>("hover", "hover (reference)", "tab:brown"); }
MethodInfo randomMethod() { return referenceMethod<RandomActor>("random", "random (reference)", "tab:gray"); }
MethodInfo greedyMethod() { return referenceMethod<GreedyActor>("greedy", "greedy (reference)", "black"); }

}  // namespace uabs::learn
