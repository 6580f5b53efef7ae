#include "hf_obstacle_map/synthetic_scan.h"

#include <glob.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

namespace hf_obstacle_map {

std::vector<Ray2> loadNpyPattern(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  char magic[6];
  f.read(magic, 6);
  if (!f || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw std::runtime_error(path + ": not a .npy file");
  unsigned char ver[2];
  f.read(reinterpret_cast<char*>(ver), 2);
  std::size_t header_len = 0;
  if (ver[0] == 1) {
    unsigned char l[2];
    f.read(reinterpret_cast<char*>(l), 2);
    header_len = l[0] | (l[1] << 8);
  } else {
    unsigned char l[4];
    f.read(reinterpret_cast<char*>(l), 4);
    header_len = l[0] | (l[1] << 8) | (l[2] << 16) | (static_cast<std::size_t>(l[3]) << 24);
  }
  std::string header(header_len, ' ');
  f.read(&header[0], static_cast<std::streamsize>(header_len));
  if (!f) throw std::runtime_error(path + ": truncated header");
  if (header.find("'<f4'") == std::string::npos) throw std::runtime_error(path + ": expected dtype <f4");
  if (header.find("'fortran_order': False") == std::string::npos)
    throw std::runtime_error(path + ": expected C order");
  const auto s = header.find("'shape': (");
  if (s == std::string::npos) throw std::runtime_error(path + ": no shape");
  std::size_t rows = 0, cols = 0;
  if (std::sscanf(header.c_str() + s + 10, "%zu, %zu)", &rows, &cols) != 2 || cols != 2 || rows == 0)
    throw std::runtime_error(path + ": expected shape (N, 2)");
  std::vector<float> data(rows * 2);
  f.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (!f) throw std::runtime_error(path + ": truncated data");
  std::vector<Ray2> out(rows);
  for (std::size_t i = 0; i < rows; ++i) out[i] = Ray2{data[2 * i], data[2 * i + 1]};
  return out;
}

std::vector<Ray2> generatedMid360Pattern(std::size_t n) {
  // Two incommensurate rotations (like Livox's Risley prisms) give a non-repetitive pattern: the azimuth
  // sweeps at a fast rate and the elevation oscillates between -7 and 52 deg at an irrational ratio.
  std::vector<Ray2> out(n);
  const double el_min = -7.0 * M_PI / 180.0, el_max = 52.0 * M_PI / 180.0;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double az = std::fmod(i * 2.0 * M_PI * golden * 37.0, 2.0 * M_PI);
    const double u = 0.5 - 0.5 * std::cos(2.0 * M_PI * std::fmod(i * golden * 0.731, 1.0));
    out[i] = Ray2{static_cast<float>(az), static_cast<float>(el_min + u * (el_max - el_min))};
  }
  return out;
}

std::vector<Ray2> defaultMid360Pattern(std::string* source) {
  std::vector<std::string> candidates;
  if (const char* p = std::getenv("HF_MID360_PATTERN")) candidates.emplace_back(p);
  if (const char* venv = std::getenv("VIRTUAL_ENV")) {
    glob_t g;
    const std::string pat = std::string(venv) + "/lib/python3*/site-packages/mujoco_lidar/scan_mode/mid360.npy";
    if (glob(pat.c_str(), 0, nullptr, &g) == 0)
      for (std::size_t i = 0; i < g.gl_pathc; ++i) candidates.emplace_back(g.gl_pathv[i]);
    globfree(&g);
  }
  for (const auto& c : candidates) {
    try {
      auto p = loadNpyPattern(c);
      if (source) *source = "mujoco-lidar mid360.npy (" + c + ")";
      return p;
    } catch (const std::exception&) {
    }
  }
  if (source) *source = "generated Mid-360-like rosette";
  return generatedMid360Pattern(800000);
}

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Slab test: entry distance of the ray into an axis-aligned box (inf if missed).
float boxEntry(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& mn, const Eigen::Vector3f& mx) {
  float t0 = 0.f, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-9f) {
      if (o[a] < mn[a] || o[a] > mx[a]) return kInf;
      continue;
    }
    float ta = (mn[a] - o[a]) / d[a], tb = (mx[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > 0.f ? t0 : kInf;
}
}  // namespace

float Scene::cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const {
  // Exit distance from the room box.
  float t = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-9f) t = std::min(t, (room_max[a] - o[a]) / d[a]);
    else if (d[a] < -1e-9f) t = std::min(t, (room_min[a] - o[a]) / d[a]);
  }
  for (const auto& b : boxes) t = std::min(t, boxEntry(o, d, b.min, b.max));
  for (const auto& c : cylinders) {
    const float ox = o.x() - c.x, oy = o.y() - c.y;
    const float a = d.x() * d.x() + d.y() * d.y();
    if (a < 1e-12f) continue;
    const float b = 2.f * (ox * d.x() + oy * d.y());
    const float cc = ox * ox + oy * oy - c.radius * c.radius;
    const float disc = b * b - 4.f * a * cc;
    if (disc < 0.f) continue;
    const float tc = (-b - std::sqrt(disc)) / (2.f * a);
    if (tc <= 0.f) continue;
    const float z = o.z() + tc * d.z();
    if (z >= 0.f && z <= c.height) t = std::min(t, tc);
  }
  return t;
}

Scene Scene::office() {
  Scene s;
  s.boxes.push_back(SceneBox{Eigen::Vector3f(2.0f, 1.5f, 0.0f), Eigen::Vector3f(3.2f, 2.3f, 0.75f)});    // desk
  s.boxes.push_back(SceneBox{Eigen::Vector3f(-4.5f, -3.5f, 0.0f), Eigen::Vector3f(-3.9f, -2.0f, 1.9f)});  // cabinet
  s.cylinders.push_back(SceneCylinder{-2.0f, 2.0f, 0.25f, 2.6f});                                        // pillar
  s.cylinders.push_back(SceneCylinder{1.8f, -1.0f, 0.22f, 1.75f});                                       // person
  return s;
}

Cloud simulateScan(const Scene& scene, const std::vector<Ray2>& pattern, std::size_t offset, std::size_t count,
                   const Eigen::Vector3f& sensor_pos, float max_range, float noise_std, unsigned seed) {
  Cloud out;
  out.reserve(count);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, noise_std > 0.f ? noise_std : 1.f);
  for (std::size_t i = 0; i < count && !pattern.empty(); ++i) {
    const Ray2& r = pattern[(offset + i) % pattern.size()];
    const Eigen::Vector3f d(std::cos(r.elevation) * std::cos(r.azimuth), std::cos(r.elevation) * std::sin(r.azimuth),
                            std::sin(r.elevation));
    float t = scene.cast(sensor_pos, d);
    if (noise_std > 0.f) t += noise(rng);
    if (!std::isfinite(t) || t > max_range || t <= 0.f) continue;
    const Eigen::Vector3f p = d * t;
    out.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  out.width = static_cast<uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

}  // namespace hf_obstacle_map
