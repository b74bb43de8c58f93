// Reading the link meshes a URDF names: STL (binary and ASCII) and Wavefront
// OBJ, into mesh_fit::Mesh (vertices shared, in the file's units). Host only;
// throws ImportError (exit 2) naming the file and what is wrong.
#pragma once

#include <string>

#include "import_error.hpp"
#include "mesh_fit.hpp"

namespace handplan::import {

// By extension (case-insensitive): .stl, .obj. Anything else (a COLLADA .dae
// included) is an error naming the file.
mesh_fit::Mesh read_mesh(const std::string& path);

mesh_fit::Mesh read_stl(const std::string& path);
mesh_fit::Mesh read_obj(const std::string& path);

}  // namespace handplan::import
