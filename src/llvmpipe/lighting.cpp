// E24 as GL's fixed-function lighting, evaluated per vertex and interpolated (Gouraud, E20):
//   pipetrace  I = C (ka I_amb + Σ Ii kd max(0, N.L)) + Σ Ii ks max(0, R.V)^n
//   GL         I = Ma I_amb + Σ (Ma Ia_i + Md Id_i max(0, N.L) + Ms Is_i max(0, N.H)^shininess)
// with Ma = ka C, Md = kd C, Ms = ks (white), Id_i = Is_i = Ii and no per-light ambient: the
// same terms, except that GL's specular uses the half vector H = unit(L + V) (Blinn) where E24
// uses the reflected ray R (Phong), so highlights differ in size. Colours are not compared
// (bench --scaling compares time and covered pixels); the work per vertex is the same kind.
#include "llvmpipe/lighting.h"

#include <GL/gl.h>

#include <algorithm>

#include "scene/transforms.h"

namespace pt::llvmpipe {
namespace {

void material(const Material& m) {
  const dvec3 c = m.colour;
  const GLfloat ambient[4] = {GLfloat(m.ka * c.r), GLfloat(m.ka * c.g), GLfloat(m.ka * c.b), 1};
  const GLfloat diffuse[4] = {GLfloat(m.kd * c.r), GLfloat(m.kd * c.g), GLfloat(m.kd * c.b), 1};
  const GLfloat specular[4] = {GLfloat(m.ks), GLfloat(m.ks), GLfloat(m.ks), 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, ambient);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, diffuse);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, GLfloat(std::clamp(m.n, 0.0, 128.0)));  // GL's range
}

// One point or directional light, in eye space (E6): w = 1 a position, w = 0 a direction
// towards the light.
void light(GLenum id, const Light& l, const dmat4& view) {
  const dvec4 p =
      l.type == Light::Point ? view * dvec4(l.position, 1) : view * dvec4(-l.direction, 0);
  const GLfloat position[4] = {GLfloat(p.x), GLfloat(p.y), GLfloat(p.z), GLfloat(p.w)};
  const GLfloat none[4] = {0, 0, 0, 1};
  const GLfloat intensity[4] = {GLfloat(l.intensity.r), GLfloat(l.intensity.g),
                                GLfloat(l.intensity.b), 1};
  glEnable(id);
  glLightfv(id, GL_POSITION, position);
  glLightfv(id, GL_AMBIENT, none);
  glLightfv(id, GL_DIFFUSE, intensity);
  glLightfv(id, GL_SPECULAR, intensity);
}

}  // namespace

void set_lighting(const Scene& scene, size_t object) {
  const dmat4 view = view_matrix(scene.camera).matrix;
  dvec3 ambient(0.0);
  GLenum next = GL_LIGHT0;
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient)
      ambient += l.intensity;
    else if (next <= GL_LIGHT7)
      light(next++, l, view);
  const GLfloat model_ambient[4] = {GLfloat(ambient.r), GLfloat(ambient.g), GLfloat(ambient.b), 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
  // V = unit(E - P) towards the eye at the eye-space origin, as E24's, not GL's default (0, 0, 1).
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
  material(scene.objects[object].material);
  glEnable(GL_NORMALIZE);  // unit normals after the normal matrix, as E7's are
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
}

}  // namespace pt::llvmpipe
