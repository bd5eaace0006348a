#pragma once
/// Opt-in stored paths (experiment option "output": {"paths": true}; docs/formats.md "Stored
/// paths"): a trial's positions as little-endian float64 x, y, z triples, zlib-compressed and
/// base64-encoded into the trial's JSON line, so any trial can be rendered without re-planning.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rmpbench {

/// The "path" field of a trial record: {"encoding": "zlib-base64-f64le-xyz", "points": N,
/// "data": "..."}. Lossless: decodePath(encodePath(p)) == p bit for bit.
nlohmann::json encodePath(const std::vector<Eigen::Vector3d>& path_m);
/// The positions of a "path" field; InputError naming `where` if it is malformed.
std::vector<Eigen::Vector3d> decodePath(const nlohmann::json& field, const std::string& where);

}  // namespace rmpbench
