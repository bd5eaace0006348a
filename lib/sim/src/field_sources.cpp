#include "rmpbench/sim/field_sources.h"

namespace rmpbench {

void FieldRaySource::observe(double /*t_s*/, Vec3f x_m) {
  x_obs_ = x_m;
  observed_ = true;
}

RmpSum FieldRaySource::obstacleSum(Vec3f /*x_m*/, Vec3f v_mps) {
  if (!observed_) return RmpSum{};
  const RayPolicyEval e = rays_.evaluate(esdf_, x_obs_, v_mps);
  rays_hit_ = e.rays_hit;
  return e.obstacles;
}

void FieldRaySource::copyObservation(Observation& out) const {
  out.dir_W.clear();
  out.distance_m.clear();
  const PolicyParams& p = rays_.policy();
  out.scale = p.normalize_by_rays ? 1.f / static_cast<float>(rays_.numRays()) : 1.f;
  if (!observed_) return;
  std::vector<float> d;
  rays_.hitDistances(esdf_, x_obs_, d);
  for (size_t i = 0; i < d.size(); ++i) {
    if (!(d[i] >= 0.f && d[i] < p.radius_m)) continue;  // the hit rule of evaluate()
    out.dir_W.push_back(rays_.directions()[i]);
    out.distance_m.push_back(d[i]);
  }
}

void EsdfPairSource::observe(double /*t_s*/, Vec3f x_m) {
  count_ = esdfPair(esdf_, policy_, trilinear_, x_m, &dir_W_, &distance_m_) ? 1 : 0;
}

RmpSum EsdfPairSource::obstacleSum(Vec3f /*x_m*/, Vec3f v_mps) {
  RmpSum sum;
  accumulateObservation(policy_, view(), v_mps, &sum);
  return sum;
}

void EsdfPairSource::copyObservation(Observation& out) const {
  out.dir_W.assign(count_, dir_W_);
  out.distance_m.assign(count_, distance_m_);
  out.scale = 1.f;
}

}  // namespace rmpbench
