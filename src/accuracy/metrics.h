// How far a pipeline image is from the accuracy reference (reference.h): colour error, wrong
// inside/outside decisions at silhouettes, the highlight, and surfaces shown behind others.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "accuracy/reference.h"
#include "run/pipeline.h"

namespace pt {

// A pipeline image at the reference's size, row 0 at the top.
struct Rendered {
  int width = 0, height = 0;
  std::vector<float> rgb;             // 3 per pixel
  std::vector<float> coverage;        // the fraction of the pixel's samples a polygon covered
  std::vector<int32_t> object, part;  // what the sample nearest the pixel centre shows; -1 none
  // Optional (rendered_from fills it): every fragment drawn at that sample, won or lost, as
  // (object, part); pixel p's are fragments[fragment_offsets[p] .. fragment_offsets[p + 1]).
  std::vector<uint32_t> fragment_offsets;
  std::vector<std::array<int32_t, 2>> fragments;
};

// From a run on a sample grid s = samples_per_side (1, 2 or 4) times the image each way:
// colour from the run's resolved image (or its frame when s = 1), coverage the fraction of the
// s x s samples a span won, object and part (Bezier: the patch of the face, surface->face_patch;
// sphere: 0; polygons: the face) from sample (s/2, s/2) of the pixel, the nearest its centre,
// and the (object, part) of every fragment the raster stage made at that sample.
// The image is the depth buffer's size / s; std::invalid_argument if that does not divide.
Rendered rendered_from(const Scene& scene, const RunResult& run, int samples_per_side);

struct Brightest {
  double value = 0;  // the mean of the three channels, clamped to [0, 1]
  int x = -1, y = -1;
};

struct AccuracyError {
  int width = 0, height = 0;
  // Over all pixels, on colours clamped to [0, 1]; per channel r, g, b and their mean.
  std::array<double, 3> rmse{}, max_abs{};
  double rmse_mean = 0, max_abs_mean = 0;
  // Pixels whose coverage differs from the reference's by more than 1/2: the pixel is on the
  // wrong side of a silhouette.
  int64_t coverage_wrong = 0;
  // The brightest pixel of each image (ties: the first in row order), and rendered - reference.
  struct {
    Brightest reference, rendered;
    double difference = 0;
  } highlight;
  // Pixels showing another (object, part) than the reference's centre ray meets first, where
  // that ray does meet the shown (object, part), farther (by a relative 1e-6): a surface seen
  // through one in front of it. A different part at a seam is not counted, nor one at a
  // silhouette against the background. When the rendered image lists its fragments, the pipeline
  // must also have drawn a fragment of the nearer (object, part) at the sample and lost it:
  // where a coarse tessellation falls short of the true silhouette of a surface in front of
  // another (a teapot's body before its handle), the surface behind shows through a gap in the
  // geometry, not because of the depth order.
  int64_t depth_order_wrong = 0;
  std::vector<std::array<int, 2>> depth_order_examples;  // the first few such pixels (x, y)
  ojson to_json() const;
};

// std::invalid_argument when the two images differ in size (or an array does not fit its size).
AccuracyError compare(const ReferenceImage& reference, const Rendered& rendered,
                      const Scene& scene);

}  // namespace pt
