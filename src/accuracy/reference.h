// The accuracy reference: the scene's smooth surfaces themselves, ray-cast through every pixel,
// with the reflection model (E24) evaluated at the true normal. Not a pipeline stage: the
// independent answer a pipeline run is measured against (`pipetrace bench --accuracy`).
//
// Same camera and pixel mapping as the pipeline: the ray through the image point (x, y) (pixel
// (i, j) is [i, i+1) x [j, j+1), row 0 at the top) reaches the view plane at the eye-space point
//   (xs a h, ys h, D),  xs = 2x/W - 1,  ys = 1 - 2y/H,  a = W/H,
// which E10, E14 and E15 send back to (x, y). Its direction is that point (E6's U, V, N axes in
// world space), so the parameter t of a hit is ze / D, and D <= ze <= F (the clip volume's near
// and far planes, E11) is 1 <= t <= F/D.
#pragma once
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "scene/scene.h"

namespace pt {

struct Ray {
  dvec3 origin, direction;  // world space: the points origin + t direction
  // hits are taken in [tmin, tmax]
  double tmin = 0, tmax = std::numeric_limits<double>::infinity();
};

// Where a ray meets the scene. The normal is the true surface's, unit, world space, on the side
// of the object's front faces (E9), even where a surface that is not culled is seen from behind
// (as the pipeline's normals are).
struct Hit {
  int32_t object = -1;  // -1: nothing
  int32_t part = -1;    // Bezier: the patch; polygons: the face; sphere: 0
  double t = std::numeric_limits<double>::infinity();
  dvec3 point{0.0}, normal{0.0};
  // texture coordinates at the hit (polygons: over the fan from corner 0; patches: (u, v))
  dvec2 uv{0.0};
  bool hit() const { return object >= 0; }
};

// Every object's surface, prepared once for many rays: spheres analytically, Bezier patches by
// Newton's method in a hierarchy of sub-patch boxes, everything else by its planar polygons.
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // The eye's ray through the image point (x, y), in pixels of the image (scene.image_width() x
  // scene.image_height()); t from 1 (the view plane) to F / D (the far plane).
  Ray pixel_ray(double x, double y) const;
  // The nearest hit in [tmin, tmax]; the back of a culled surface lets the ray through (E9).
  // Ties go to the object drawn first, then the lower part (E19 keeps the first of equal depths).
  Hit nearest(const Ray& ray) const;
  // The nearest hit of one part of one object alone, by the same rules.
  Hit on_part(const Ray& ray, int32_t object, int32_t part) const;
  // E24 at the hit with the scene's lights, as the pipeline evaluates it (reflection.h), not
  // clamped; the material (or texel) colour for an unlit object; the background for no hit.
  dvec3 colour(const Hit& hit) const;
  // E14's screen depth of a hit, zs = F (1 - D/ze) / (F - D); 1 for none.
  double depth(const Hit& hit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The reference image, image_width() x image_height(), row 0 at the top.
struct ReferenceImage {
  int width = 0, height = 0, k = 0;
  // 3 per pixel: the mean of the k x k rays' colours, each clamped to [0, 1]
  std::vector<float> rgb;
  std::vector<float> coverage;  // the fraction of the k x k rays that hit something
  // From the ray through the pixel's centre:
  std::vector<int32_t> object, part;  // -1 for none
  std::vector<float> depth;           // zs (E14), 1 for none
  std::vector<double> t;              // the hit's t (ze / D), infinity for none
  std::vector<dvec3> point, normal;   // world space; 0 for none
  ojson to_json() const;              // a summary: size, rays, pixels hit, mean coverage
};

// Each pixel (i, j): k x k rays through (i + (a + 1/2)/k, j + (b + 1/2)/k), a, b = 0 .. k-1, and
// the ray through its centre. Rows are split between `threads` threads; the result does not
// depend on how many.
ReferenceImage ray_cast(const Scene& scene, int k, int threads = 2);

}  // namespace pt
