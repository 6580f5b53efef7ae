#include "hf_obstacle_map/cloud_filter.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include <pcl/filters/voxel_grid.h>

namespace hf_obstacle_map {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("hf_obstacle_map filter: " + what);
}
bool finite(double x) { return std::isfinite(x); }
}  // namespace

void FilterParams::validate() const {
  require(finite(footprint_radius) && footprint_radius >= 0, "footprint_radius must be finite and >= 0");
  require(finite(body_margin) && body_margin >= 0, "body_margin must be finite and >= 0");
  require(finite(body_height) && body_height >= 0, "body_height must be finite and >= 0");
  require(finite(ground_z) && finite(ceiling_z) && ground_z < ceiling_z, "need finite ground_z < ceiling_z");
  require(finite(min_range) && min_range >= 0, "min_range must be finite and >= 0");
  require(finite(max_range) && max_range > min_range, "max_range must be finite and > min_range");
  require(finite(voxel_leaf) && voxel_leaf >= 0, "voxel_leaf must be finite and >= 0 (0 = off)");
  require(voxel_leaf == 0 || voxel_leaf >= 0.005, "voxel_leaf below 5 mm overflows the PCL voxel index");
  require(finite(clearing_voxel_leaf) && (clearing_voxel_leaf == 0 || clearing_voxel_leaf >= 0.005),
          "clearing_voxel_leaf must be 0 (off) or >= 0.005");
  require(finite(max_xy_range) && max_xy_range >= 0, "max_xy_range must be finite and >= 0 (0 = off)");
}

std::string FilterStats::summary() const {
  std::ostringstream s;
  s << "input " << input << ", non-finite " << non_finite << ", out of range " << out_of_range << ", body "
    << body << ", ground " << ground << ", ceiling " << ceiling << " -> obstacles " << obstacles
    << ", clearing " << clearing;
  return s.str();
}

CloudFilter::CloudFilter(const FilterParams& params) : params_(params) { params_.validate(); }

void CloudFilter::voxelize(Cloud& cloud, double leaf_size) const {
  if (leaf_size <= 0 || cloud.size() < 2) return;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(leaf_size);
  grid.setLeafSize(leaf, leaf, leaf);
  Cloud::Ptr input(new Cloud);
  input->swap(cloud);
  grid.setInputCloud(input);
  grid.filter(cloud);
}

FilterStats CloudFilter::apply(const Cloud& in, const Eigen::Isometry3f& base_T_sensor, Cloud& obstacles,
                               Cloud* clearing) const {
  FilterStats st;
  st.input = in.size();
  obstacles.clear();
  if (clearing) clearing->clear();
  obstacles.reserve(in.size());
  const float r_body = static_cast<float>(params_.footprint_radius + params_.body_margin);
  const float r_body2 = r_body * r_body;
  const float z_body = static_cast<float>(params_.body_height + params_.body_margin);
  const float min_r2 = static_cast<float>(params_.min_range * params_.min_range);
  const float max_r2 = static_cast<float>(params_.max_range * params_.max_range);
  const float ground = static_cast<float>(params_.ground_z), ceiling = static_cast<float>(params_.ceiling_z);
  const float max_xy2 = static_cast<float>(params_.max_xy_range * params_.max_xy_range);
  const Eigen::Matrix3f R = base_T_sensor.linear();
  const Eigen::Vector3f t = base_T_sensor.translation();
  // One pass instead of a chain of PCL filters: pcl::removeNaNFromPointCloud trusts `is_dense` (a driver that
  // sets it wrongly would let NaN through) and PCL has no cylinder crop; the voxel grid below is PCL's.
  for (const auto& p : in.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++st.non_finite;
      continue;
    }
    const Eigen::Vector3f ps(p.x, p.y, p.z);
    const float r2 = ps.squaredNorm();
    if (r2 < min_r2 || r2 > max_r2) {
      ++st.out_of_range;
      continue;
    }
    const Eigen::Vector3f pb = R * ps + t;
    const float xy2 = pb.x() * pb.x() + pb.y() * pb.y();
    if (xy2 < r_body2 && pb.z() < z_body) {
      ++st.body;
      continue;
    }
    if (max_xy2 > 0 && xy2 > max_xy2) {
      ++st.out_of_range;
      continue;
    }
    if (pb.z() < ground || pb.z() > ceiling) {
      if (pb.z() < ground) ++st.ground; else ++st.ceiling;
      if (clearing) clearing->push_back(pcl::PointXYZ(pb.x(), pb.y(), pb.z()));
      continue;
    }
    obstacles.push_back(pcl::PointXYZ(pb.x(), pb.y(), pb.z()));
  }
  voxelize(obstacles, params_.voxel_leaf);
  obstacles.width = static_cast<uint32_t>(obstacles.size());
  obstacles.height = 1;
  obstacles.is_dense = true;
  st.obstacles = obstacles.size();
  if (clearing) {
    voxelize(*clearing, params_.clearing_voxel_leaf);
    clearing->width = static_cast<uint32_t>(clearing->size());
    clearing->height = 1;
    clearing->is_dense = true;
    st.clearing = clearing->size();
  }
  return st;
}

std::vector<Eigen::Vector2d> floorCells(const Cloud& base_points, const Eigen::Isometry3d& map_T_base, double cell) {
  if (!(cell > 0) || !std::isfinite(cell)) throw std::invalid_argument("floorCells: cell must be finite and > 0");
  const double inv = 1.0 / cell;
  std::unordered_set<int64_t> seen;
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : base_points.points) {
    const Eigen::Vector3d o = map_T_base * Eigen::Vector3d(p.x, p.y, p.z);
    const int64_t cx = static_cast<int64_t>(std::floor(o.x() * inv)), cy = static_cast<int64_t>(std::floor(o.y() * inv));
    if (!seen.insert(cx * 2000003LL + cy).second) continue;
    out.emplace_back((cx + 0.5) * cell, (cy + 0.5) * cell);
  }
  return out;
}

}  // namespace hf_obstacle_map
