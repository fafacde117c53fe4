#include "drivers/sim/camera.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace lookout::sim {
namespace {

constexpr double kNear = 1e-3;
constexpr double kSurfaceTileMetres = 2.0;  // floor and ceiling photos repeat every 2 m

// The camera's frame in the map: forward, left, up (unit, right-handed).
struct CameraFrame {
  Eigen::Vector3d c, f, l, u;
};

CameraFrame frame_of(const Eigen::Vector3d& centre, const Pose2D& robot, const PtzPose& ptz) {
  const double yaw = robot.theta + ptz.pan;
  const double pitch = ptz.tilt;
  CameraFrame fr;
  fr.c = centre;
  fr.f = {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
  fr.l = {-std::sin(yaw), std::cos(yaw), 0.0};
  fr.u = fr.f.cross(fr.l);
  return fr;
}

// splitmix64: a small, good-enough generator, seeded per frame for reproducible noise.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

// Unit Gaussian samples drawn once (Box-Muller); frames index them randomly.
const std::array<float, 65536>& gaussian_table() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    Rng rng{12345};
    for (std::size_t i = 0; i < t.size(); i += 2) {
      const double r = std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
      const double phi = 2.0 * std::numbers::pi * rng.uniform();
      t[i] = static_cast<float>(r * std::cos(phi));
      t[i + 1] = static_cast<float>(r * std::sin(phi));
    }
    return t;
  }();
  return table;
}

float face_shade(const Eigen::Vector3d& n, bool two_sided) {
  if (n.z() > 0.5) return 1.0f;
  if (n.z() < -0.5) return 0.7f;
  const Eigen::Vector2d light = Eigen::Vector2d(0.6, 0.8);
  double d = n.head<2>().dot(light);
  if (two_sided) d = std::abs(d);
  return static_cast<float>(0.82 + 0.18 * std::max(0.0, d));
}

}  // namespace

CameraRenderer::CameraRenderer(const World& world, CameraOptions options)
    : options_(std::move(options)) {
  if (auto err = options_.validate()) {
    throw std::invalid_argument("camera option " + err->key + ": " + err->message);
  }
  auto keep = [this](const std::shared_ptr<const Texture>& t) {
    if (!t) throw std::invalid_argument("world surface without a texture (world not loaded?)");
    textures_.push_back(t);
    return t.get();
  };
  auto add = [&](Quad q) {
    const double w = q.e1.norm(), h = q.e2.norm();
    q.texels_per_metre = static_cast<float>(
        std::max(q.texture->width() * q.u_repeat / w, q.texture->height() * q.v_repeat / h));
    quads_.push_back(q);
  };

  // Floor and ceiling span the walls' bounding box (plus a margin).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& w : world.walls) {
    lo = lo.cwiseMin(w.a).cwiseMin(w.b);
    hi = hi.cwiseMax(w.a).cwiseMax(w.b);
  }
  lo -= Eigen::Vector2d(1, 1);
  hi += Eigen::Vector2d(1, 1);
  const Eigen::Vector2d ext = hi - lo;
  {
    Quad q;
    q.p0 = {lo.x(), hi.y(), 0.0};
    q.e1 = {ext.x(), 0, 0};
    q.e2 = {0, -ext.y(), 0};
    q.normal = {0, 0, 1};
    q.texture = keep(world.floor.texture);
    if (!world.floor.texture_path.empty()) {
      q.u_repeat = static_cast<float>(ext.x() / kSurfaceTileMetres);
      q.v_repeat = static_cast<float>(ext.y() / kSurfaceTileMetres);
    }
    q.shade = 0.9f;
    add(q);
    q.p0 = {lo.x(), lo.y(), world.ceiling_height};
    q.e2 = {0, ext.y(), 0};
    q.normal = {0, 0, -1};
    q.texture = keep(world.ceiling.texture);
    q.shade = 0.95f;
    add(q);
  }
  for (const auto& w : world.walls) {
    Quad q;
    const Eigen::Vector2d d = w.b - w.a;
    q.p0 = {w.a.x(), w.a.y(), w.height};
    q.e1 = {d.x(), d.y(), 0};
    q.e2 = {0, 0, -w.height};
    q.normal = Eigen::Vector3d(-d.y(), d.x(), 0).normalized();
    q.two_sided = true;
    q.texture = keep(w.surface.texture);
    if (w.tile_width > 0 && !w.surface.texture_path.empty()) {
      const double tile_height =
          w.tile_width * q.texture->height() / static_cast<double>(q.texture->width());
      q.u_repeat = static_cast<float>(d.norm() / w.tile_width);
      q.v_repeat = static_cast<float>(w.height / tile_height);
    }
    q.shade = face_shade(q.normal, true);
    add(q);
  }
  auto add_box = [&](const Box& b, const Texture* front, const Texture* sides, int object) {
    const Eigen::Vector2d f2 = b.forward();
    const Eigen::Vector3d f(f2.x(), f2.y(), 0), l(-f2.y(), f2.x(), 0), z(0, 0, 1);
    const Eigen::Vector3d c = b.position;
    const double hd = b.depth / 2, hw = b.width / 2, h = b.height;
    const Eigen::Vector3d top = c + z * h;
    struct Face {
      Eigen::Vector3d p0, e1, e2, n;
      const Texture* tex;
    };
    const Face faces[] = {
        {top + f * hd - l * hw, l * b.width, -z * h, f, front},
        {top - f * hd + l * hw, -l * b.width, -z * h, -f, sides},
        {top + l * hw + f * hd, -f * b.depth, -z * h, l, sides},
        {top - l * hw - f * hd, f * b.depth, -z * h, -l, sides},
        {top + f * hd - l * hw, l * b.width, -f * b.depth, z, sides},
        {c - f * hd - l * hw, l * b.width, f * b.depth, -z, sides},
    };
    for (const Face& face : faces) {
      Quad q;
      q.p0 = face.p0;
      q.e1 = face.e1;
      q.e2 = face.e2;
      q.normal = face.n;
      q.texture = face.tex;
      q.shade = face_shade(face.n, false);
      q.object = object;
      add(q);
    }
  };
  for (const auto& fu : world.furniture) {
    add_box(fu.box, keep(fu.front.texture), keep(Texture::solid(fu.color)), -1);
  }
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const auto& o = world.objects[i];
    add_box(o.box, keep(o.texture.texture), keep(Texture::solid(o.texture.color)),
            static_cast<int>(i));
  }
}

double CameraRenderer::focal_length_px(double zoom) const {
  return pinhole::focal_length_px(options_.width, CameraDescription::rad(options_.hfov_deg), zoom);
}

double CameraRenderer::horizontal_fov(double zoom) const {
  return pinhole::fov_of(options_.width, focal_length_px(zoom));
}

double CameraRenderer::vertical_fov(double zoom) const {
  return pinhole::fov_of(options_.height, focal_length_px(zoom));
}

Eigen::Vector3d CameraRenderer::optical_centre(const Pose2D& robot) const {
  return {robot.x + options_.mount_forward * std::cos(robot.theta),
          robot.y + options_.mount_forward * std::sin(robot.theta), options_.mount_height};
}

std::optional<Eigen::Vector2d> CameraRenderer::project(const Eigen::Vector3d& p,
                                                       const Pose2D& robot,
                                                       const PtzPose& ptz) const {
  const CameraFrame fr = frame_of(optical_centre(robot), robot, ptz);
  const Eigen::Vector3d q = p - fr.c;
  const double z = q.dot(fr.f);
  if (z <= kNear) return std::nullopt;
  const double fpx = focal_length_px(ptz.zoom);
  return Eigen::Vector2d(options_.width / 2.0 - fpx * q.dot(fr.l) / z,
                         options_.height / 2.0 - fpx * q.dot(fr.u) / z);
}

cv::Mat CameraRenderer::render(const Pose2D& robot, const PtzPose& ptz, std::uint64_t frame_seed,
                               cv::Mat* object_labels) const {
  if (!(ptz.zoom >= 1.0) || !std::isfinite(ptz.zoom)) {
    throw std::invalid_argument("CameraRenderer::render: zoom must be at least 1");
  }
  const int W = options_.width, H = options_.height;
  const double F = focal_length_px(ptz.zoom);
  const CameraFrame fr = frame_of(optical_centre(robot), robot, ptz);
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);

  std::vector<double> depth(n, std::numeric_limits<double>::infinity());
  std::vector<int> hit(n, -1);
  std::vector<float> tex_u(n), tex_v(n), lod(n);

  // Per-pixel ray d = f + a * (-l) + b * (-u), a and b the pixel centre's offsets over F.
  std::vector<double> col_a(static_cast<std::size_t>(W)), row_b(static_cast<std::size_t>(H));
  for (int c = 0; c < W; ++c) col_a[static_cast<std::size_t>(c)] = (c + 0.5 - W / 2.0) / F;
  for (int r = 0; r < H; ++r) row_b[static_cast<std::size_t>(r)] = (r + 0.5 - H / 2.0) / F;

  for (std::size_t qi = 0; qi < quads_.size(); ++qi) {
    const Quad& q = quads_[qi];
    const Eigen::Vector3d to_cam = fr.c - q.p0;
    const double side = q.normal.dot(to_cam);
    if (!q.two_sided && side <= 0) continue;

    // Clip the quad against the near plane and bound its projection.
    const Eigen::Vector3d corners[4] = {q.p0, q.p0 + q.e1, q.p0 + q.e1 + q.e2, q.p0 + q.e2};
    Eigen::Vector3d cam[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d d = corners[k] - fr.c;
      cam[k] = {-d.dot(fr.l), -d.dot(fr.u), d.dot(fr.f)};
    }
    double cmin = 1e18, cmax = -1e18, rmin = 1e18, rmax = -1e18;
    int kept = 0;
    auto include = [&](const Eigen::Vector3d& p) {
      const double x = W / 2.0 + F * p.x() / p.z(), y = H / 2.0 + F * p.y() / p.z();
      cmin = std::min(cmin, x);
      cmax = std::max(cmax, x);
      rmin = std::min(rmin, y);
      rmax = std::max(rmax, y);
      ++kept;
    };
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& p = cam[k];
      const Eigen::Vector3d& nxt = cam[(k + 1) % 4];
      if (p.z() >= kNear) include(p);
      if ((p.z() >= kNear) != (nxt.z() >= kNear)) {
        const double s = (kNear - p.z()) / (nxt.z() - p.z());
        include(p + s * (nxt - p));
      }
    }
    if (kept == 0) continue;
    const int c0 = std::max(0, static_cast<int>(std::floor(cmin - 0.5)));
    const int c1 = std::min(W - 1, static_cast<int>(std::ceil(cmax - 0.5)));
    const int r0 = std::max(0, static_cast<int>(std::floor(rmin - 0.5)));
    const int r1 = std::min(H - 1, static_cast<int>(std::ceil(rmax - 0.5)));
    if (c0 > c1 || r0 > r1) continue;

    // Along a ray, n.d, d.e1 and d.e2 are linear in (a, b): evaluate them incrementally.
    const Eigen::Vector3d R = -fr.l, U = -fr.u;
    const double K = -q.normal.dot(to_cam);  // n . (p0 - c)
    const double inv_e1 = 1.0 / q.e1.squaredNorm(), inv_e2 = 1.0 / q.e2.squaredNorm();
    const double k1 = to_cam.dot(q.e1), k2 = to_cam.dot(q.e2);
    const double nf = q.normal.dot(fr.f), nr = q.normal.dot(R), nu = q.normal.dot(U);
    const double e1f = q.e1.dot(fr.f), e1r = q.e1.dot(R), e1u = q.e1.dot(U);
    const double e2f = q.e2.dot(fr.f), e2r = q.e2.dot(R), e2u = q.e2.dot(U);
    const double lod_scale = q.texels_per_metre / F;
    for (int r = r0; r <= r1; ++r) {
      const double b = row_b[static_cast<std::size_t>(r)];
      const double nrow = nf + b * nu, e1row = e1f + b * e1u, e2row = e2f + b * e2u;
      const std::size_t base = static_cast<std::size_t>(r) * static_cast<std::size_t>(W);
      for (int c = c0; c <= c1; ++c) {
        const double a = col_a[static_cast<std::size_t>(c)];
        const double denom = nrow + a * nr;
        if (std::abs(denom) < 1e-12) continue;
        const double t = K / denom;
        const std::size_t i = base + static_cast<std::size_t>(c);
        if (t <= 0 || t >= depth[i]) continue;
        const double u = (k1 + t * (e1row + a * e1r)) * inv_e1;
        if (u < 0 || u > 1) continue;
        const double v = (k2 + t * (e2row + a * e2r)) * inv_e2;
        if (v < 0 || v > 1) continue;
        depth[i] = t;
        hit[i] = static_cast<int>(qi);
        tex_u[i] = static_cast<float>(u);
        tex_v[i] = static_cast<float>(v);
        // Footprint of the pixel on the surface: range / F, stretched by the obliquity.
        const double d2 = 1.0 + a * a + b * b;
        lod[i] = static_cast<float>(t * d2 / std::abs(denom) * lod_scale);
      }
    }
  }

  Rng rng{frame_seed * 0x2545f4914f6cdd1dULL + 1};
  const float gain =
      static_cast<float>(1.0 + options_.lighting_variation * (2.0 * rng.uniform() - 1.0));
  cv::Mat shaded(H, W, CV_32FC3);
  if (object_labels) object_labels->create(H, W, CV_16SC1);
  for (int r = 0; r < H; ++r) {
    auto* out = shaded.ptr<float>(r);
    std::int16_t* labels = object_labels ? object_labels->ptr<std::int16_t>(r) : nullptr;
    for (int c = 0; c < W; ++c) {
      const std::size_t i =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(W) + static_cast<std::size_t>(c);
      float* px = out + 3 * c;
      if (hit[i] < 0) {
        px[0] = px[1] = px[2] = 0;
        if (labels) labels[c] = -1;
        continue;
      }
      const Quad& q = quads_[static_cast<std::size_t>(hit[i])];
      float u = tex_u[i] * q.u_repeat, v = tex_v[i] * q.v_repeat;
      u -= std::floor(u);
      v -= std::floor(v);
      q.texture->sample(u, v, lod[i], px);
      const float s = q.shade * gain;
      px[0] *= s;
      px[1] *= s;
      px[2] *= s;
      if (labels) labels[c] = static_cast<std::int16_t>(q.object);
    }
  }
  if (options_.blur_sigma > 0) {
    cv::GaussianBlur(shaded, shaded, cv::Size(0, 0), options_.blur_sigma);
  }
  if (options_.noise_sigma > 0) {
    const auto& g = gaussian_table();
    const float sigma = static_cast<float>(options_.noise_sigma);
    auto* p = shaded.ptr<float>(0);
    const std::size_t count = n * 3;
    for (std::size_t i = 0; i < count; i += 4) {
      std::uint64_t bits = rng.next();
      for (std::size_t k = 0; k < 4 && i + k < count; ++k, bits >>= 16) {
        p[i + k] += sigma * g[bits & 0xffff];
      }
    }
  }
  cv::Mat image;
  shaded.convertTo(image, CV_8UC3);
  return image;
}

}  // namespace lookout::sim
