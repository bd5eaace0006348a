#pragma once
/// Obstacle sources that read a voxel distance field (docs/method.md §1, §4): N rays
/// sphere-traced through the ESDF (rmp-ray) and the one ESDF pair (esdf baseline).
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/sim/obstacle_source.h"

namespace rmpbench {

/// Rays through the ESDF (paper eq. 8): the pairs of an observation are the rays of `rays` that
/// hit within the policy radius from the observation's origin x_obs, scaled 1/N when normalizing
/// by the ray count. The pairs are a function of x_obs alone and their sum at velocity v is
/// RayPolicyCpu::evaluate(x_obs, v), so the held observation is summed by that fused SIMD trace
/// from x_obs rather than stored: when observing every step it gives today's numbers bit for
/// bit, and a held observation costs a trace per control step, like a fresh one.
class FieldRaySource final : public ObstacleSource {
 public:
  /// `rays` and the field must outlive the source.
  FieldRaySource(const RayPolicyCpu& rays, FieldView esdf) : rays_(rays), esdf_(esdf) {}
  void observe(double t_s, Vec3f x_m) override;
  RmpSum obstacleSum(Vec3f x_m, Vec3f v_mps) override;
  void copyObservation(Observation& out) const override;
  /// Rays that hit within the radius in the last obstacleSum().
  int raysHit() const { return rays_hit_; }

 private:
  const RayPolicyCpu& rays_;
  FieldView esdf_;
  Vec3f x_obs_;
  bool observed_ = false;
  int rays_hit_ = 0;
};

/// The ESDF pair (esdfPair: d = ESDF(x), direction = −∇d̂): at most one pair per observation,
/// summed by accumulateObservation with scale 1.
class EsdfPairSource final : public ObstacleSource {
 public:
  /// `trilinear`: trilinear distance lookup, else nearest voxel. The field must outlive the source.
  EsdfPairSource(const PolicyParams& policy, bool trilinear, FieldView esdf)
      : policy_(policy), trilinear_(trilinear), esdf_(esdf) {}
  void observe(double t_s, Vec3f x_m) override;
  RmpSum obstacleSum(Vec3f x_m, Vec3f v_mps) override;
  void copyObservation(Observation& out) const override;

 private:
  ObservationView view() const { return ObservationView{&dir_W_, &distance_m_, count_, 1.f}; }
  PolicyParams policy_;
  bool trilinear_;
  FieldView esdf_;
  Vec3f dir_W_;
  float distance_m_ = 0.f;
  int count_ = 0;
};

}  // namespace rmpbench
