#include "hf_obstacle_map/obstacle_map.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace hf_obstacle_map {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("hf_obstacle_map map: " + what);
}
bool prob(double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; }
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
struct CellHash {
  std::size_t operator()(const std::pair<int, int>& c) const {
    return std::hash<long long>()((static_cast<long long>(c.first) << 32) ^ static_cast<unsigned>(c.second));
  }
};
// OcTree that can rebuild itself: OctoMap 1.9's deleteNode() trips an assertion (and leaks the child array)
// when a node loses its last child, so the rolling window copies the leaves it keeps into a fresh tree.
class RollingOcTree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  // Creates the node at `depth` on the path of `key` (a leaf: no children) and sets its log-odds.
  void setLeafAtDepth(const octomap::OcTreeKey& key, unsigned depth, float log_odds) {
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
    }
    octomap::OcTreeNode* n = root;
    for (unsigned d = 0; d < depth; ++d) {
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - d));
      n = nodeChildExists(n, pos) ? getNodeChild(n, pos) : createNodeChild(n, pos);
    }
    n->setLogOdds(log_odds);
  }
};

std::unique_ptr<octomap::OcTree> makeTree(const MapParams& p) {
  auto t = std::make_unique<RollingOcTree>(p.resolution);
  t->setProbHit(p.prob_hit);
  t->setProbMiss(p.prob_miss);
  t->setClampingThresMin(p.clamp_min);
  t->setClampingThresMax(p.clamp_max);
  t->setOccupancyThres(p.occupancy_threshold);
  return t;
}
}  // namespace

void MapParams::validate() const {
  require(std::isfinite(resolution) && resolution >= 0.01 && resolution <= 1.0, "resolution must be in [0.01, 1] m");
  require(std::isfinite(max_ray_range) && max_ray_range > resolution, "max_ray_range must be > resolution");
  require(std::isfinite(map_radius) && map_radius > resolution, "map_radius must be > resolution");
  require(prob(prob_hit) && prob_hit > 0.5, "prob_hit must be in (0.5, 1)");
  require(prob(prob_miss) && prob_miss < 0.5, "prob_miss must be in (0, 0.5)");
  require(prob(clamp_min) && prob(clamp_max) && clamp_min < occupancy_threshold && occupancy_threshold < clamp_max,
          "need 0 < clamp_min < occupancy_threshold < clamp_max < 1");
  require(prob(occupancy_threshold), "occupancy_threshold must be in (0, 1)");
  require(prune_every >= 1, "prune_every must be >= 1");
  require(std::isfinite(min_obstacle_z) && std::isfinite(max_obstacle_z) && min_obstacle_z < max_obstacle_z,
          "need finite min_obstacle_z < max_obstacle_z");
  require(std::isfinite(people_radius) && people_radius >= 0.0, "people_radius must be finite and >= 0");
  require(std::isfinite(dynamic_decay_time) && dynamic_decay_time > 0.0, "dynamic_decay_time must be finite and > 0");
}

ObstacleMap::ObstacleMap(const MapParams& params) : params_(params) {
  params_.validate();
  tree_ = makeTree(params_);
  ring_n_ = 2 * static_cast<int>(std::ceil(params_.max_ray_range / params_.resolution)) + 7;
  ring_nz_ = static_cast<int>(std::ceil((params_.max_obstacle_z - params_.min_obstacle_z) / params_.resolution)) + 4;
  ring_.assign(static_cast<std::size_t>(ring_n_) * ring_n_ * ring_nz_, RingCell{});
}

ObstacleMap::RingCell& ObstacleMap::ringCell(const octomap::OcTreeKey& k, octomap::key_type kz0) {
  const int iz = std::min(ring_nz_ - 1, static_cast<int>(k[2]) - static_cast<int>(kz0));
  const std::size_t ix = k[0] % ring_n_, iy = k[1] % ring_n_;
  return ring_[(static_cast<std::size_t>(iz) * ring_n_ + iy) * ring_n_ + ix];
}

void ObstacleMap::clear() {
  tree_ = makeTree(params_);
  updates_ = 0;
  std::fill(ring_.begin(), ring_.end(), RingCell{});
  dynamic_.clear();
}

struct ObstacleMap::Scan {
  octomap::point3d origin;
  octomap::key_type kz0 = 0, kz1 = 0;  // the z band of tracked free space
  uint16_t stamp = 0;                  // this scan's ring stamp
  std::size_t n_cached = 0;            // free cells skipped: already clamped free
  octomap::KeySet occupied, endpoints;
  octomap::KeyRay ray;
};

UpdateStats ObstacleMap::update(const Cloud& obstacles, const Cloud* clearing, const Eigen::Vector3f& sensor_origin,
                                const Eigen::Vector2f& robot_xy, double cloud_stamp,
                                const std::vector<Eigen::Vector2f>* people) {
  UpdateStats st;
  const auto t0 = std::chrono::steady_clock::now();
  Scan scan;
  scan.origin = octomap::point3d(sensor_origin.x(), sensor_origin.y(), sensor_origin.z());
  // Free space is only tracked inside the obstacle band (plus one voxel): cells above or below it can never be
  // published, and skipping them saves a third of the updates in a 2.6 m high room.
  scan.kz0 = tree_->coordToKey(params_.min_obstacle_z - params_.resolution);
  scan.kz1 = tree_->coordToKey(params_.max_obstacle_z + params_.resolution);
  // Free cells: one world-aligned ring buffer of cells around the sensor (x, y modulo ring_n_, z in the band)
  // does both jobs in the single access each ray step makes: dedup within the scan (`seen` == this scan's
  // stamp) and the "already clamped free" cache across scans (a free update of such a cell is a no-op in
  // OctoMap, which only returns early after a tree search). The cell's full key is kept as a tag, so a slot
  // reused for another cell starts over (unknown = update it). Only cells that may change end up in
  // free_keys_. Rays span at most 2 R + 3 cells around the sensor < ring_n_, so within one scan two cells
  // never share a slot. Occupied wins over free (as OctoMap's insertPointCloud) via the occupied KeySet.
  if (++scan_stamp_ == 0) {  // 16-bit wrap: forget every stamp
    for (auto& c : ring_) c.seen = 0;
    scan_stamp_ = 1;
  }
  scan.stamp = scan_stamp_;
  free_keys_.clear();
  st.obstacle_points = castRays(obstacles, true, scan);
  // Ground / ceiling hits: free space along the ray, endpoint not marked (it is not an obstacle).
  if (clearing) st.clearing_points = castRays(*clearing, false, scan);
  st.free_cells = applyScan(scan);
  if (params_.people_radius > 0.0 && std::isfinite(cloud_stamp)) decayDynamic(scan.occupied, cloud_stamp, people, st);
  st.dynamic_voxels = dynamic_.size();
  st.free_cells_cached = scan.n_cached;
  st.occupied_cells = scan.occupied.size();
  st.insert_ms = msSince(t0);

  center_ = robot_xy;
  if (++updates_ % static_cast<unsigned>(params_.prune_every) == 0) {
    const auto t1 = std::chrono::steady_clock::now();
    st.pruned = pruneOutside(robot_xy, params_.map_radius);
    st.prune_ms = msSince(t1);
  }
  return st;
}

// One ray per distinct endpoint voxel (OctoMap's discretised update), from the sensor to the voxel centre.
// Rays longer than max_ray_range are truncated and their endpoint is not marked (a max-range reading).
std::size_t ObstacleMap::castRays(const Cloud& cloud, bool mark_endpoint, Scan& scan) {
  std::size_t n = 0;
  scan.endpoints.clear();
  for (const auto& p : cloud.points) {
    octomap::OcTreeKey k;
    if (!tree_->coordToKeyChecked(octomap::point3d(p.x, p.y, p.z), k) || !scan.endpoints.insert(k).second) continue;
    ++n;
    octomap::point3d end = tree_->keyToCoord(k);
    const octomap::point3d d = end - scan.origin;
    const double len = d.norm();
    bool hit = mark_endpoint;
    if (len > params_.max_ray_range) {
      end = scan.origin + d.normalized() * static_cast<float>(params_.max_ray_range);  // as OctoMap
      hit = false;
    }
    if (hit) scan.occupied.insert(k);
    if (!tree_->computeRayKeys(scan.origin, end, scan.ray)) continue;
    for (const auto& rk : scan.ray) {
      if (rk[2] < scan.kz0 || rk[2] > scan.kz1) continue;
      RingCell& c = ringCell(rk, scan.kz0);
      const uint32_t tag = (static_cast<uint32_t>(rk[0]) << 16) | rk[1];
      if (c.tag != tag) {
        c.tag = tag;
        c.seen = 0;
        c.clamped = 0;
      }
      if (c.seen == scan.stamp) continue;
      c.seen = scan.stamp;
      if (c.clamped) ++scan.n_cached;
      else free_keys_.push_back(rk);
    }
  }
  return n;
}

std::size_t ObstacleMap::applyScan(const Scan& scan) {
  // Few updates (the steady state: most cells cached): non-lazy, OctoMap keeps the inner nodes and pruning up
  // to date along each updated path, cheaper than a full updateInnerOccupancy() pass. Many updates (a fresh
  // map, a big move): lazy updates, then one inner-node pass and one prune pass over the tree.
  const bool lazy = free_keys_.size() + scan.occupied.size() > kLazyAbove;
  const float clamp_min_log = tree_->getClampingThresMinLog();
  std::size_t n_free = 0;
  for (const auto& k : free_keys_) {
    if (scan.occupied.count(k)) continue;
    const octomap::OcTreeNode* n = tree_->updateNode(k, false, lazy);
    ringCell(k, scan.kz0).clamped = (n != nullptr && n->getLogOdds() <= clamp_min_log) ? 1 : 0;
    ++n_free;
  }
  for (const auto& k : scan.occupied) {
    tree_->updateNode(k, true, lazy);
    if (k[2] >= scan.kz0 && k[2] <= scan.kz1) {
      RingCell& c = ringCell(k, scan.kz0);
      if (c.tag == ((static_cast<uint32_t>(k[0]) << 16) | k[1])) c.clamped = 0;
    }
  }
  if (lazy) {
    tree_->updateInnerOccupancy();
    tree_->prune();
  }
  return n_free;
}

void ObstacleMap::decayDynamic(const octomap::KeySet& hits, double stamp, const std::vector<Eigen::Vector2f>* people,
                               UpdateStats& st) {
  const bool anyone = people != nullptr && !people->empty();
  if (!anyone && dynamic_.empty()) return;  // the usual scan with nobody in view: nothing to tag or decay
  const float r2 = static_cast<float>(params_.people_radius * params_.people_radius);
  for (const auto& k : hits) {
    bool near_person = false;
    if (anyone) {
      const octomap::point3d c = tree_->keyToCoord(k);
      for (const auto& p : *people)
        if ((Eigen::Vector2f(c.x(), c.y()) - p).squaredNorm() <= r2) {
          near_person = true;
          break;
        }
    }
    if (near_person) dynamic_[k] = stamp;
    else dynamic_.erase(k);  // hit where nobody is: furniture, keep it until rays clear it
  }
  const float free_log = tree_->getClampingThresMinLog();
  for (auto it = dynamic_.begin(); it != dynamic_.end();) {
    // a stamp far behind the last hit is a clock jump (a bag replayed again): decay too
    const double age = stamp - it->second;
    if (age <= params_.dynamic_decay_time && age >= -1.0) {
      ++it;
      continue;
    }
    if (tree_->search(it->first) != nullptr) {
      tree_->setNodeValue(it->first, free_log);
      ++st.decayed;
    }
    it = dynamic_.erase(it);
  }
}

std::size_t ObstacleMap::pruneOutside(const Eigen::Vector2f& center, double radius) {
  const double r2 = radius * radius;
  // A big (pruned) leaf is kept when any part of it is inside: its nearest xy point is within the radius.
  auto inside = [&](const octomap::OcTree::leaf_iterator& it) {
    const double half = 0.5 * it.getSize();
    const double ex = std::max(0.0, std::abs(it.getX() - center.x()) - half);
    const double ey = std::max(0.0, std::abs(it.getY() - center.y()) - half);
    return ex * ex + ey * ey <= r2;
  };
  std::size_t outside = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (!inside(it)) ++outside;
  if (outside == 0) return 0;
  auto fresh = makeTree(params_);
  auto* rolling = static_cast<RollingOcTree*>(fresh.get());
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (inside(it)) rolling->setLeafAtDepth(it.getKey(), it.getDepth(), it->getLogOdds());
  rolling->updateInnerOccupancy();
  tree_ = std::move(fresh);
  for (auto& c : ring_) c.clamped = 0;  // dropped cells are unknown again
  return outside;
}

template <class F>
void ObstacleMap::forEachOccupiedCell(F&& f) const {
  const double res = tree_->getResolution();
  const double r2 = params_.map_radius * params_.map_radius;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const double ex = std::max(0.0, std::abs(it.getX() - center_.x()) - 0.5 * size);
    const double ey = std::max(0.0, std::abs(it.getY() - center_.y()) - 0.5 * size);
    if (ex * ex + ey * ey > r2) continue;  // outside the rolling window (not pruned yet)
    if (size <= res * 1.5) {
      const float z = static_cast<float>(it.getZ());
      if (z >= params_.min_obstacle_z && z <= params_.max_obstacle_z &&
          (Eigen::Vector2f(static_cast<float>(it.getX()), static_cast<float>(it.getY())) - center_).squaredNorm() <= r2)
        f(Eigen::Vector3f(static_cast<float>(it.getX()), static_cast<float>(it.getY()), z));
      continue;
    }
    const int n = static_cast<int>(std::lround(size / res));
    const double x0 = it.getX() - 0.5 * size + 0.5 * res, y0 = it.getY() - 0.5 * size + 0.5 * res,
                 z0 = it.getZ() - 0.5 * size + 0.5 * res;
    for (int k = 0; k < n; ++k) {
      const float z = static_cast<float>(z0 + k * res);
      if (z < params_.min_obstacle_z || z > params_.max_obstacle_z) continue;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if ((Eigen::Vector2f(static_cast<float>(x0 + i * res), static_cast<float>(y0 + j * res)) - center_)
                  .squaredNorm() <= r2)
            f(Eigen::Vector3f(static_cast<float>(x0 + i * res), static_cast<float>(y0 + j * res), z));
    }
  }
}

std::vector<Eigen::Vector2f> ObstacleMap::obstacles2d() const {
  const double res = tree_->getResolution();
  std::unordered_set<std::pair<int, int>, CellHash> seen;
  std::vector<Eigen::Vector2f> out;
  const bool skip_dynamic = !params_.publish_dynamic && !dynamic_.empty();
  forEachOccupiedCell([&](const Eigen::Vector3f& c) {
    if (skip_dynamic && dynamic_.count(tree_->coordToKey(c.x(), c.y(), c.z()))) return;
    const std::pair<int, int> cell(static_cast<int>(std::floor(c.x() / res)), static_cast<int>(std::floor(c.y() / res)));
    if (seen.insert(cell).second) out.emplace_back(c.x(), c.y());
  });
  return out;
}

std::vector<Eigen::Vector3f> ObstacleMap::occupiedVoxels() const {
  std::vector<Eigen::Vector3f> out;
  forEachOccupiedCell([&](const Eigen::Vector3f& c) { out.push_back(c); });
  return out;
}

bool ObstacleMap::isOccupied(const Eigen::Vector3f& p) const {
  const octomap::OcTreeNode* n = tree_->search(p.x(), p.y(), p.z());
  return n != nullptr && tree_->isNodeOccupied(n);
}

}  // namespace hf_obstacle_map
