#pragma once
/// @file
/// The true geometry of the four objects of the paper's experiments (Miller et
/// al. 2003, Fig. 5) as modelled in data/models: a coffee mug, a phone handset,
/// an Erlenmeyer flask and a model airplane. Each is a closed triangle mesh
/// (every edge in exactly two triangles, counter-clockwise seen from outside)
/// in its model frame: metres, z up, the table top is the plane z = 0 and the
/// object stands on it centred on the origin in x and y. The meshes are more
/// than the primitives that approximate them in the YAML models:
/// - mug: hollow (4 mm wall, 8 mm floor), flat bottom with a rounded foot,
/// rounded rim, and a
///   curved handle at +x (a torus section of rounded-rectangle cross-section),
///   faired into the wall. A single surface of genus 1.
/// - phone: a handset 21 cm long along x, rounded all over; the ear and mouth
/// pieces are the two
///   ends, which reach down to the table, bridged by a thinner handle.
/// - flask: a hollow 2 mm glass Erlenmeyer flask, 18 cm tall, rounded base,
/// conical body, neck
///   with a beaded lip.
/// - airplane: 40 cm fuselage along x (nose at +x) resting on its belly,
/// tapered wings of 36 cm
///   span, tapered tail plane and a vertical tail fin, all faired into the
///   fuselage.
/// Generated deterministically; tools/make_object_meshes writes them as
/// data/models/<name>.ply.

#include <string>
#include <vector>

#include "model/mesh.h"

namespace model {

TriangleMesh MugMesh();
TriangleMesh PhoneMesh();
TriangleMesh FlaskMesh();
TriangleMesh AirplaneMesh();

/// {"mug", "phone", "flask", "airplane"}.
const std::vector<std::string>& ObjectMeshNames();

/// The mesh of the object called `name` (one of ObjectMeshNames()). Throws
/// std::invalid_argument for any other name.
TriangleMesh ObjectMesh(const std::string& name);

}  // namespace model
