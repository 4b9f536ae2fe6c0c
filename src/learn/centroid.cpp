// Reference policy "centroid": fly toward the centroid of the ground users inside the
// operating area, hover when there are none (or when no move gets nearer to it).

#include <limits>

#include "reference_method.hpp"

namespace uabs::learn {

namespace {

class CentroidActor final : public env::Actor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::UabsEnv& env, Rng&) override {
    const auto& params = env.params();
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (const auto& v : *env.observation().vehicles)
      if (params.area.contains(v.position)) {
        sum += v.position;
        ++n;
      }
    if (n == 0) return {0, 1.0};
    const Vec2 centroid = sum / static_cast<double>(n);
    int best = 0;  // hover first: it wins ties (e.g. when the UABS is at the centroid)
    double best_d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < env::kNumActions; ++a) {
      const Vec2 p = env::moveUabs(env.uabsPosition(), a, params.uabs.speed_mps, params.step_s, params.uabs.diagonal,
                                   params.area);
      const double d = (p - centroid).squaredNorm();
      if (d < best_d - 1e-12) {
        best = a;
        best_d = d;
      }
    }
    return {best, 1.0};
  }
};

}  // namespace

MethodInfo centroidMethod() {
  return referenceMethod<CentroidActor>("centroid", "centroid (reference)", "tab:purple");
}

}  // namespace uabs::learn
