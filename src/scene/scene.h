// The scene: what the user wrote in scene.json, validated, with every default made explicit.
#pragma once
#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/json.h"
#include "base/vec.h"

namespace pt {

// A mistake in the user's input: says which file, where in it, and what was expected.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// none: the material colour as it is; flat: E24 once per polygon (E25); gouraud: E24 at the
// vertices, intensities interpolated (E20, E21); phong: normals interpolated, E24 per pixel (E22).
enum class Shading { None, Flat, Gouraud, Phong };
const char* to_string(Shading s);

// How colours, normals and texture coordinates are interpolated across a polygon: in screen
// space as the lecture does (E20-E22), or perspective-correct (E26). Depth is always E18.
enum class Interpolation { Affine, Perspective };
const char* to_string(Interpolation i);

enum class Sampling { Nearest, Bilinear };
const char* to_string(Sampling s);

// The rasterizer's arithmetic (E16, E17). exact: vertices snapped to 1/256 pixel and every
// decision made in 64-bit integers. float / double: the lecture's incremental form,
// x += dx/dy per scanline, in that precision, kept so a learner can watch it fail.
enum class Arithmetic { Exact, Float, Double };
const char* to_string(Arithmetic a);

// The knob value named `name`, if any of `options` has that name.
template <class E>
std::optional<E> from_string(const std::string& name, std::initializer_list<E> options) {
  for (E e : options)
    if (name == to_string(e)) return e;
  return std::nullopt;
}

// The z-buffer's number format (E19): 32-bit float, or unsigned integers of 16 or 24 bits
// holding round(zs * (2^n - 1)).
enum class DepthFormat { Float32, Unorm16, Unorm24 };
const char* to_string(DepthFormat f);

// An image to map onto polygons, RGB as stored (no gamma), row 0 at the top. Texture
// coordinates (u, v) = (0, 0) are the image's bottom-left corner and (1, 1) its top-right (as
// in OBJ files); the image repeats outside [0, 1].
struct Texture {
  std::string source;  // the file, or "checker"
  int width = 0, height = 0;
  std::vector<float> rgb;
  Sampling sampling = Sampling::Bilinear;
};

struct Material {
  dvec3 colour{0.8, 0.8, 0.8};
  double ka = 1.0, kd = 0.8, ks = 0.0, n = 10.0;  // E24
  std::shared_ptr<const Texture> texture;         // when set, its colour takes C's place in E24
};

// One step of an object's transform list (E2-E4, or a matrix given row by row).
struct TransformStep {
  std::string kind;  // "translate", "scale", "rotate_x", "rotate_y", "rotate_z", "matrix"
  ojson value;       // as written, for the trace
  dmat4 matrix{1.0};
};

// Keyframes (E5: "the animation provides a time-varying transformation"). Times in seconds.
// linear: straight between keys (rotations by slerp, never the long way round); smooth:
// Catmull-Rom through the keys for translate and scale, and slerp eased in and out for rotate.
enum class Easing { Linear, Smooth };
const char* to_string(Easing e);
struct VecKey {
  double t;
  dvec3 value;
};
struct RotKey {
  double t;
  dvec3 axis;  // unit
  double degrees;
};
struct Animation {
  std::vector<VecKey> translate, scale;
  std::vector<RotKey> rotate;
  Easing easing = Easing::Linear;
  bool empty() const { return translate.empty() && scale.empty() && rotate.empty(); }
};
struct CameraAnimation {
  std::vector<VecKey> eye, target;
  Easing easing = Easing::Linear;
  bool empty() const { return eye.empty() && target.empty(); }
};

// Where in its keys an animated object (or the camera) is at one frame, for the trace.
struct AnimationState {
  int frame = 0;
  double t = 0;
  dmat4 matrix{1.0};  // M_anim(t) = T(t) R(t) S(t), applied after the transform list
  // per track: the two keys, the fraction u between them, the value
  ojson tracks = ojson::object();
};

// A curved surface an object was tessellated from (its polygons are that tessellation). Kept so
// the accuracy reference can ray-cast the surface itself, and so a knob can re-tessellate it.
struct Surface {
  enum Kind { Sphere, Bezier } kind = Sphere;
  std::string name;   // "sphere", "teapot" or "bezier", as written
  double radius = 1;  // sphere: centred at the model-space origin
  // bezier (and the teapot): model space, see scene/bezier.h
  std::vector<std::array<dvec3, 16>> patches;
  // sphere: icosphere frequency (20 f^2 triangles); patch: f x f quads, 2 triangles each
  int tessellation = 1;
  bool exact_normals = false;        // vertex normals from the surface itself, not E23's averages
  std::vector<uint32_t> face_patch;  // bezier: per face of the object, the patch it tessellates
};

// One object with its own polygons, after the hierarchy has been flattened: `parent` is the
// index of the parent object (-1 for a root); parents always come before their children.
struct Object {
  std::string name;
  std::string path;  // JSON path in the scene file, e.g. "objects[0].children[1]"
  int parent = -1;
  std::vector<TransformStep> transform;
  dmat4 local{1.0};  // E5: Mn ... M2 M1 of its own transform list (times M_anim(t) if animated)
  dmat4 still{1.0};  // Mn ... M1 alone, before any animation
  Animation animation;
  std::optional<AnimationState> state;  // set for an animated object once a frame is chosen
  Material material;
  Shading shading = Shading::Flat;  // the scene's, unless the object (or a parent) says otherwise
  bool cull = true;
  bool front_ccw = false;         // E9: clockwise front faces unless the scene says otherwise
  std::vector<dvec3> vertices;    // model space
  std::vector<uint32_t> corners;  // polygon corners, indices into vertices
  // polygon f is corners[face_offsets[f] .. face_offsets[f+1])
  std::vector<uint32_t> face_offsets;
  std::vector<dvec3> normals;      // model-space vertex normals, if given (else E23)
  std::vector<dvec2> uv;           // texture coordinates per vertex, if given
  std::optional<Surface> surface;  // set when the polygons tessellate a curved surface
  size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
};

struct Camera {
  dvec3 eye{0, 0, 0}, target{0, 0, 1}, up{0, 1, 0};  // E6
  double D = 1.0, F = 100.0, h = 1.0;                // E10: view plane, far plane, half-height
  CameraAnimation animation;
  std::optional<AnimationState> state;
};

struct Light {
  enum Type { Ambient, Point, Directional } type = Ambient;
  dvec3 intensity{1, 1, 1};
  dvec3 position{0, 0, 0};   // point lights
  dvec3 direction{0, 0, 1};  // directional lights: the way the light travels
};

struct Scene {
  std::string file;  // where it was read from, for messages and the trace
  // The pixel grid every stage draws on: the image's size times sample_side() each way. With one
  // sample per pixel (the lecture's) it is the image itself.
  int width = 64, height = 48;
  int samples = 1;  // per pixel: 1, 4 or 16, on an ordered 1x1, 2x2 or 4x4 grid
  int sample_side() const { return samples == 16 ? 4 : samples == 4 ? 2 : 1; }
  int image_width() const { return width / sample_side(); }
  int image_height() const { return height / sample_side(); }
  // Changes the samples per pixel (1, 4 or 16), keeping the image's size; InputError if the
  // sample grid would pass the size limits below.
  void set_samples(int n);
  dvec3 background{0, 0, 0};
  Camera camera;
  Shading shading = Shading::Flat;  // the default for objects that do not choose
  Interpolation interpolation = Interpolation::Affine;
  Arithmetic arithmetic = Arithmetic::Exact;
  DepthFormat depth_format = DepthFormat::Float32;
  std::vector<Light> lights;
  std::vector<Object> objects;  // parents before children, in file order (E5 draw order)
  double fps = 24;              // frame f is at time f / fps
  int first_frame = 0, last_frame = 0;
  bool animated() const;
  ojson defaults_applied = ojson::object();  // JSON path -> value, for every default used
  ojson overrides = ojson::object();         // JSON path -> value, for every command-line override
  ojson source;                              // the scene as written, for the trace
  bool lit() const;                          // any object shaded with E24, and a light to do it
  bool lit(const Object& o) const;           // this object
  // The one decision of how an object is shaded: as it asks, or None (its colour as it is) when
  // E24 has no light to work with. Every stage and picture that shades asks this.
  Shading shading_of(const Object& o) const { return lit(o) ? o.shading : Shading::None; }

  size_t polygon_count() const;
  // A command-line override of a knob: applied, and written down in place of its default.
  void override_knob(const std::string& section, const std::string& key, const std::string& value);
};

constexpr int kMaxImageSide = 16384;                // refused above this, per side
constexpr long long kMaxImagePixels = 1LL << 26;    // and above 64 Mpixel in all
constexpr long long kMaxTexturePixels = 1LL << 24;  // a texture of more than 16 Mpixel is refused

}  // namespace pt
