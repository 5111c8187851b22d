// Pictures of every stage's state, as PNG files beside the stage's JSON, so a learner without a
// browser, a lab report, a slide or a grader's feedback can show them. They are drawn only by
// write_trace (when asked), from RunResult::stages, after the pipeline has run: tracing without
// pictures costs nothing.
//
// Each picture has a title, a drawing, a legend and a scale (a grid with numbered lines or
// numbered pixel rows and columns). Colours are the Okabe-Ito palette, which readers with
// colour-blindness can tell apart; line styles (solid, dashed) and marks (squares, crosses)
// say the same again. A picture point (px, py) lies in picture pixel (floor(px), floor(py)).
#pragma once
#include <array>
#include <cstdint>

#include "run/pipeline.h"

namespace pt {

// Draws the pictures of every traced stage into the trace folder (DIR/02-eye/top.png, ...) and
// names them in that stage's JSON header as "pictures": [{"file": ..., "shows": ...}]. Call
// before Recorder::write_stages. --stages, --polygons and --window apply as to the records.
void draw_pictures(const Scene& scene, const Plan& plan, const RunResult& result,
                   Recorder& recorder);

// ---- What the pictures draw, for tests and for readers who measure them.

struct Rgb {
  uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};
namespace okabe_ito {
constexpr Rgb black{0, 0, 0}, orange{230, 159, 0}, sky{86, 180, 233}, green{0, 158, 115},
    yellow{240, 228, 66}, blue{0, 114, 178}, vermillion{213, 94, 0}, purple{204, 121, 167};
}
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kFront = okabe_ito::blue;         // cull: a face kept (E9), solid
constexpr Rgb kCulled = okabe_ito::vermillion;  // cull: a face culled, dashed
constexpr Rgb kFrustum = okabe_ito::black;      // eye: the frustum's edges
constexpr Rgb kViewPlane = okabe_ito::green;    // eye: z = D
constexpr Rgb kFarPlane = okabe_ito::purple;    // eye: z = F
Rgb object_colour(uint32_t object);             // eye, clip, screen: polygons by object
// raster, depth: polygon k of the screen stage's list (Span::polygon; draw order), six colours
// in turn, so that neighbours in draw order differ.
Rgb polygon_colour(uint32_t k);
// The colour c at `percent` strength on white: tint(c, 35) is a clipped-off part or a covered
// raster cell, tint(c, 60) a depth-test cell. Integer arithmetic, so tests can redo it.
Rgb tint(Rgb c, int percent);

// From scene units (u across, v down the page when sy > 0) to a picture point:
// px = ox + sx u, py = oy + sy v.
struct Mapping {
  double ox = 0, oy = 0, sx = 1, sy = 1;
  dvec2 operator()(double u, double v) const { return {ox + sx * u, oy + sy * v}; }
};

// 02-eye/top.png and 04-clip/top.png: u = x, v = z of eye space (z up the page, sy < 0);
// 02-eye/side.png and 04-clip/side.png: u = z, v = y (y up, sy < 0). The scale is the same
// across and up; it fits the drawn polygons, the eye, the view plane and (unless more than
// 1.5 times farther than anything drawn) the far plane.
enum class EyeAxis { Top, Side };
Mapping eye_mapping(const Scene& scene, const StageOutputs& stages, const TraceFilter& filter,
                    EyeAxis axis);
// 03-cull/cull.png, 04-clip/clip.png, 05-screen/screen.png: u, v are pixel x, y (E15), with a
// margin of a quarter of the image on every side for what the viewport clips off.
Mapping screen_mapping(const Scene& scene);
// 06-raster/raster.png and 07-depth/depth-test.png: image pixel (i, j) is the square
// [ox + m i, ox + m (i + 1)) x [oy + m j, oy + m (j + 1)), m = sx = sy a whole number.
Mapping raster_mapping(const Scene& scene);
// 06-raster/window.png: the same for the trace's pixel window (cut to the image), pixel x0, y0
// at its top left.
Mapping window_mapping(const std::array<int, 4>& window);
// 08-shade/terms.png, panel k: 0 ambient, 1 diffuse, 2 specular, 3 I (the frame); with a Gouraud
// polygon drawn also 4-7, the same with E24 at each pixel. Image pixel (i, j) is the square of
// side m = sx at (ox + m i, oy + m j); a panel shows only the box around the pixels drawn.
Mapping shade_mapping(const Scene& scene, const Plan& plan, const StageOutputs& stages,
                      const TraceFilter& filter, int panel);

}  // namespace pt
