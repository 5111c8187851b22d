// Wavefront OBJ meshes, read with tinyobjloader and then checked (it accepts far too much).
#pragma once
#include <string>

#include "scene/scene.h"

namespace pt {

// Fills obj.vertices, corners, face_offsets. `where` names the scene key for messages.
void load_obj(const std::string& file, const std::string& where, Object& obj);

}  // namespace pt
