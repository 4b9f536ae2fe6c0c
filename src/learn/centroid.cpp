// Reference policy "centroid": fly toward the centroid of the ground users inside the
// operating area, hover when there are none (or when no move gets nearer to it). The
// centroid is k-means with one cluster (reference_moves.hpp), the fleet form's k = U.

#include "reference_method.hpp"
#include "uabs/learn/reference_moves.hpp"

namespace uabs::learn {

namespace {

class CentroidActor final : public env::Actor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::UabsEnv& env, Rng&) override {
    const auto& params = env.params();
    const Vec2 at = env.uabsPosition();
    const auto& gues = *env.observation().vehicles;
    const std::vector<Vec2> centre = kMeansCentroids(gues, params.area, {at}, kLloydIterations, counts_);
    if (counts_[0] == 0) return {0, 1.0};
    return {moveToward(params, at, centre[0]), 1.0};
  }

 private:
  std::vector<int> counts_;
};

}  // namespace

MethodInfo centroidMethod() {
  return referenceMethod<CentroidActor>("centroid", "centroid (reference)", "tab:purple");
}

}  // namespace uabs::learn
