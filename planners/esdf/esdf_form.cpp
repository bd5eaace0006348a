#include "esdf/esdf_form.h"

#include <algorithm>
#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/presets.h"

namespace rmpbench {
namespace esdf {

namespace {

std::vector<Preset> makePresets() {
  // reference: simple_ESDF.cc as the published code ran it (docs/method.md §1.8): the code's map
  // values (ν_rep = ν_damp = 1.2, η 22·4 and 35·4, r 2.4) applied to nvblox's unsigned voxel
  // distance of the voxel containing x, direction away from that voxel's nearest site, and no
  // zero test of the obstacle metric (the ESDF policy has none; only the ray kernels do).
  Preset reference{"reference", policyPreset("reference"), EsdfOptions{}};
  reference.policy.zero_threshold = 0.0;
  Preset paper = reference;  // the same form with the paper table's ν_rep = 1.4
  paper.name = "paper";
  paper.policy.nu_rep_m = policyPreset("paper").nu_rep_m;
  // metres: the form rmpbench ran before the presets (signed metres, trilinear, central
  // differences) with the `paper` policy values.
  Preset metres{"metres", policyPreset("paper"), EsdfOptions{}};
  metres.options.units = Units::Metres;
  metres.options.trilinear = true;
  metres.options.gradient = Gradient::Central;
  metres.options.signed_distance = true;
  return {reference, paper, metres};
}

int voxelIndex(float x, float origin, float inv_voxel, int n) {
  const int i = static_cast<int>((x - origin) * inv_voxel);
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> list = makePresets();
  return list;
}

const Preset& preset(const std::string& name) {
  for (const auto& p : presets())
    if (p.name == name) return p;
  std::string known;
  for (const auto& p : presets()) known += (known.empty() ? "" : ", ") + p.name;
  throw InputError("preset: unknown esdf preset '" + name + "' (known: " + known + ")");
}

bool nearestSite(const FieldView& esdf, int i, int j, int k, int site[3]) {
  const float v = esdf.at(i, j, k);
  const bool occupied = v < 0.f;
  const int n_max = std::max(esdf.nx, std::max(esdf.ny, esdf.nz));
  const float reach = std::fabs(v) * esdf.inv_voxel_size + 1e-3f;  // ≥ the site's distance
  const int r = reach < static_cast<float>(n_max) ? static_cast<int>(std::ceil(reach)) : n_max;
  long long best = -1;
  for (int di = -r; di <= r; ++di) {
    const int ii = i + di;
    if (ii < 0 || ii >= esdf.nx) continue;
    for (int dj = -r; dj <= r; ++dj) {
      const int jj = j + dj;
      if (jj < 0 || jj >= esdf.ny) continue;
      for (int dk = -r; dk <= r; ++dk) {
        const int kk = k + dk;
        if (kk < 0 || kk >= esdf.nz) continue;
        if ((esdf.at(ii, jj, kk) < 0.f) == occupied) continue;
        const long long s = 1LL * di * di + 1LL * dj * dj + 1LL * dk * dk;
        if (best >= 0 && s >= best) continue;
        best = s;
        site[0] = ii;
        site[1] = jj;
        site[2] = kk;
      }
    }
  }
  return best >= 0;
}

bool esdfObservation(const FieldView& esdf, const PolicyParams& p, const EsdfOptions& o, Vec3f x_m,
                     Vec3f* dir_W, float* distance) {
  if (o.units == Units::Metres && o.gradient == Gradient::Central && o.signed_distance)
    return esdfPair(esdf, p, o.trilinear, x_m, dir_W, distance);  // the metres form, exactly
  if (!esdf.insideGrid(x_m.x, x_m.y, x_m.z)) return false;
  float d = o.trilinear ? esdf.trilinear(x_m.x, x_m.y, x_m.z) : esdf.nearest(x_m.x, x_m.y, x_m.z);
  if (!o.signed_distance) d = std::fabs(d);
  if (o.units == Units::Voxels) d *= esdf.inv_voxel_size;
  if (d >= p.radius_m) return false;
  float g[3];
  if (o.gradient == Gradient::Central) {
    esdf.gradient(x_m.x, x_m.y, x_m.z, g);
    g[0] = -g[0];  // toward the obstacle
    g[1] = -g[1];
    g[2] = -g[2];
  } else {
    const int i = voxelIndex(x_m.x, esdf.origin_m[0], esdf.inv_voxel_size, esdf.nx);
    const int j = voxelIndex(x_m.y, esdf.origin_m[1], esdf.inv_voxel_size, esdf.ny);
    const int k = voxelIndex(x_m.z, esdf.origin_m[2], esdf.inv_voxel_size, esdf.nz);
    int s[3];
    if (!nearestSite(esdf, i, j, k, s)) return false;
    g[0] = static_cast<float>(s[0] - i);  // from the voxel toward its site
    g[1] = static_cast<float>(s[1] - j);
    g[2] = static_cast<float>(s[2] - k);
  }
  const float gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(gn > 1e-9f)) return false;
  *dir_W = Vec3f{g[0] / gn, g[1] / gn, g[2] / gn};
  *distance = d;
  return true;
}

void EsdfSource::observe(double /*t_s*/, Vec3f x_m) {
  count_ = esdfObservation(esdf_, policy_, options_, x_m, &dir_W_, &distance_) ? 1 : 0;
}

RmpSum EsdfSource::obstacleSum(Vec3f /*x_m*/, Vec3f v_mps) {
  RmpSum sum;
  accumulateObservation(policy_, ObservationView{&dir_W_, &distance_, count_, 1.f}, v_mps, &sum);
  return sum;
}

void EsdfSource::copyObservation(Observation& out) const {
  out.dir_W.assign(count_, dir_W_);
  out.distance_m.assign(count_, distance_);
  out.scale = 1.f;
}

}  // namespace esdf
}  // namespace rmpbench
