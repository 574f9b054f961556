#include "physics/mjcf_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "model/mesh.h"
#include "model/overloaded.h"
#include "planning/friction.h"

namespace physics {
namespace internal {

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10) << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

// MuJoCo writes quaternions [w, x, y, z].
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

std::string PoseAttrs(const Eigen::Isometry3d& X) {
  return "pos=\"" + Vec(X.translation()) + "\" quat=\"" + Quat(X.linear()) + "\"";
}

// A geom of one primitive, or a mesh asset for a cone (MuJoCo has none; it collides with the
// mesh's convex hull, which for a cone is the tessellated cone itself).
struct GeomWriter {
  std::ostringstream* assets;
  int* mesh_count;

  std::string Geom(const std::string& name, const model::Shape& shape, const Eigen::Isometry3d& X,
                   const std::string& extra) {
    std::string type_size = std::visit(
        model::Overloaded{
            [](const model::Sphere& s) {
              return "type=\"sphere\" size=\"" + Num(s.radius()) + "\"";
            },
            [](const model::Cylinder& c) {
              return "type=\"cylinder\" size=\"" + Num(c.radius()) + " " + Num(c.height() / 2) +
                     "\"";
            },
            [](const model::Box& b) { return "type=\"box\" size=\"" + Vec(b.size() / 2) + "\""; },
            [&](const model::Cone& c) {
              const model::TriangleMesh mesh = model::Tessellate(c, 48);
              const std::string mesh_name = "mesh" + std::to_string((*mesh_count)++);
              *assets << "    <mesh name=\"" << mesh_name << "\" vertex=\"";
              for (size_t i = 0; i < mesh.vertices.size(); ++i) {
                *assets << (i ? " " : "") << Vec(mesh.vertices[i]);
              }
              *assets << "\"/>\n";
              return "type=\"mesh\" mesh=\"" + mesh_name + "\"";
            }},
        shape);
    return "<geom name=\"" + name + "\" " + type_size + " " + PoseAttrs(X) + " " + extra + "/>";
  }
};

// Gravity's frame G (z up) in W.
Eigen::Matrix3d GravityFrame(const model::Scene& scene) {
  Eigen::Vector3d up;
  if (scene.frame == "world") {
    up = Eigen::Vector3d::UnitZ();
  } else {
    const model::SceneObject* table = nullptr;
    for (const auto& o : scene.obstacles) {
      if (o.name == "table" && !o.primitives.empty()) table = &o;
    }
    if (!table) {
      throw std::invalid_argument(
          "frame: '" + scene.frame +
          "' has no known gravity direction: simulate needs the frame 'world' (z up) or an "
          "obstacle called 'table' with a primitive (its z axis the table's normal)");
    }
    const Eigen::Isometry3d& X_WT = table->primitives[0].X_WP;
    up = X_WT.linear().col(2);
    if (up.dot(model::CenterOfMass(scene.objects[0]) - X_WT.translation()) < 0) up = -up;
  }
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - up.x() * up;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - up.y() * up;
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = up.cross(x);
  R.col(2) = up;
  return R;
}

struct PairGeom {
  std::string name, material;
  bool box = false;  ///< An object's box primitive.
  /// A hand geom: which object geoms it pairs with (a cut box's whole box touches boxes and the
  /// obstacles, its pieces everything else).
  enum class Touches { kAll, kBoxesAndStatics, kCurved } touches = Touches::kAll;
};

}  // namespace internal

MjcfScene BuildMjcf(const model::Scene& scene, const hand::HandModel& hand,
                    const Eigen::Isometry3d& X_WH_start, const Eigen::VectorXd& preshape,
                    const PhysicsOptions& options, const std::optional<Eigen::VectorXd>& planned) {
  using internal::Num;
  using internal::PoseAttrs;
  using internal::Quat;
  using internal::Vec;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("PhysicsOptions: " + error);
  if (scene.objects.empty()) throw std::invalid_argument("objects: none to grasp");
  if (preshape.size() != static_cast<int>(hand.dofs().size())) {
    throw std::invalid_argument("preshape: " + std::to_string(preshape.size()) +
                                " values for a hand of " + std::to_string(hand.dofs().size()) +
                                " DOFs");
  }
  if (planned && planned->size() != static_cast<int>(hand.dofs().size())) {
    throw std::invalid_argument("dofs: " + std::to_string(planned->size()) +
                                " values for a hand of " + std::to_string(hand.dofs().size()) +
                                " DOFs");
  }
  auto check_material = [](const std::string& where, const std::string& m) {
    if (!planning::IsKnownMaterial(m)) {
      throw std::invalid_argument(where + ".material: unknown material '" + m + "'");
    }
  };
  MjcfScene out;
  out.R_WG = internal::GravityFrame(scene);
  const Eigen::Vector3d gravity_W = -9.81 * out.R_WG.col(2);

  std::ostringstream assets, world, contacts, equality, actuators;
  int mesh_count = 0;
  internal::GeomWriter writer{&assets, &mesh_count};
  // No geom collides by default: every pair is listed below with its materials' friction.
  const std::string no_default = "contype=\"0\" conaffinity=\"0\"";
  std::vector<internal::PairGeom> statics, hand_geoms;
  std::vector<std::vector<internal::PairGeom>> objects;

  // Obstacles: static geoms of their primitives; a table plane when there is none.
  for (const auto& o : scene.obstacles) {
    check_material("obstacles '" + o.name + "'", o.material);
    for (const auto& p : o.primitives) {
      const std::string name = "obstacle/" + o.name + "/" + p.name;
      const auto* box = std::get_if<model::Box>(&p.shape);
      if (o.name == "table" && box &&
          std::abs(p.X_WP.linear().col(2).dot(out.R_WG.col(2))) > 0.999) {
        // A table's top as a plane: MuJoCo collides a box with a cylinder or a mesh at one point,
        // on which a standing cylinder tips over; a plane gives it a contact per rim point.
        Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
        X_WT.linear() = out.R_WG;
        X_WT.translation() = p.X_WP.translation() + box->size().z() / 2 * out.R_WG.col(2);
        world << "    <geom name=\"" << name << "\" type=\"plane\" size=\"1 1 0.01\" "
              << PoseAttrs(X_WT) << " " << no_default << " rgba=\"0.6 0.5 0.4 1\"/>\n";
      } else {
        world << "    "
              << writer.Geom(name, p.shape, p.X_WP, no_default + " rgba=\"0.6 0.5 0.4 1\"") << "\n";
      }
      statics.push_back({name, o.material});
    }
  }
  if (scene.obstacles.empty()) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& o : scene.objects) {
      for (const auto& v : model::PrimitivesMesh(o, 96).vertices) {
        lowest = std::min(lowest, out.R_WG.col(2).dot(v));
      }
    }
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.linear() = out.R_WG;
    X_WT.translation() = lowest * out.R_WG.col(2);
    world << "    <geom name=\"table\" type=\"plane\" size=\"1 1 0.01\" " << PoseAttrs(X_WT) << " "
          << no_default << " rgba=\"0.6 0.5 0.4 1\"/>\n";
    statics.push_back({"table", "wood"});
  }

  // Objects: free bodies at the scene's poses.
  std::ostringstream key_qpos, key_ctrl;
  for (const auto& o : scene.objects) {
    check_material("objects '" + o.name + "'", o.material);
    out.object_names.push_back(o.name);
    objects.emplace_back();
    // The body frame B at the primitives' centroid, axes of W: a free body far from its frame's
    // origin (a camera's frame is a metre away) integrates less accurately.
    const Eigen::Vector3d p_WB = model::VolumeCentroid(o);
    world << "    <body name=\"object/" << o.name << "\" pos=\"" << Vec(p_WB)
          << "\">\n      <freejoint name=\"object/" << o.name << "\"/>\n";
    for (const auto& p : o.primitives) {
      const std::string name = "object/" + o.name + "/" + p.name;
      Eigen::Isometry3d X_BP = p.X_WP;
      X_BP.translation() -= p_WB;
      world << "      "
            << writer.Geom(
                   name, p.shape, X_BP,
                   no_default + " density=\"" + Num(options.density) + "\" rgba=\"0.2 0.5 0.9 1\"")
            << "\n";
      objects.back().push_back({name, o.material, std::holds_alternative<model::Box>(p.shape)});
    }
    world << "    </body>\n";
    key_qpos << Vec(p_WB) << " 1 0 0 0 ";
  }

  // The hand: a carrier body at the root link's start position with G's axes and three slide
  // joints, the root link inside it at its start orientation, then the URDF tree.
  const Eigen::Isometry3d X_WR = X_WH_start * hand.X_RH().inverse();
  out.approach_G = out.R_WG.transpose() * X_WH_start.linear().col(2);
  world << "    <body name=\"hand/carrier\" pos=\"" << Vec(X_WR.translation()) << "\" quat=\""
        << Quat(out.R_WG) << "\">\n";
  world << "      <inertial pos=\"0 0 0\" mass=\"0.1\" diaginertia=\"1e-4 1e-4 1e-4\"/>\n";
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[a] = 1;
    world << "      <joint name=\"hand/" << axes[a] << "\" type=\"slide\" axis=\"" << Vec(axis)
          << "\" limited=\"false\"/>\n";
    actuators << "    <general name=\"hand/" << axes[a] << "\" joint=\"hand/" << axes[a]
              << "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"" << Num(options.palm_kp)
              << "\" biasprm=\"0 " << Num(-options.palm_kp) << " " << Num(-options.palm_kv)
              << "\"/>\n";
    key_qpos << "0 ";
    key_ctrl << "0 ";
  }
  const hand::HandState start = hand::StateFromDofs(hand, preshape);
  const hand::HandState plan = hand::StateFromDofs(hand, planned ? *planned : preshape);
  const std::vector<hand::Link>& links = hand.links();
  const std::vector<hand::Joint>& joints = hand.joints();
  // Which joints a DOF drives, which are a finger's distal joint (driven on their own with
  // breakaway), and which follow through an equality.
  std::vector<int> dof_of_joint(joints.size(), -1), distal_of(joints.size(), -1);
  for (size_t k = 0; k < hand.dofs().size(); ++k) dof_of_joint[hand.dofs()[k].joint] = k;
  for (const auto& f : hand.fingers()) {
    if (f.distal_joint >= 0) distal_of[f.distal_joint] = f.proximal_joint;
  }
  std::vector<bool> closes(hand.dofs().size(), false);
  for (const auto& f : hand.fingers()) {
    if (dof_of_joint[f.proximal_joint] >= 0) closes[dof_of_joint[f.proximal_joint]] = true;
  }
  Eigen::Isometry3d X_GR = Eigen::Isometry3d::Identity();
  X_GR.linear() = out.R_WG.transpose() * X_WR.linear();
  // Depth-first, as links() is ordered; a link's body closes after all its descendants.
  std::vector<int> open;  // link indices whose body is open
  std::ostringstream hand_xml;
  auto close_until = [&](int parent_link) {
    while (!open.empty() && open.back() != parent_link) {
      open.pop_back();
      hand_xml << std::string(6 + 2 * open.size(), ' ') << "</body>\n";
    }
  };
  for (size_t l = 0; l < links.size(); ++l) {
    const hand::Link& link = links[l];
    const std::string indent(6 + 2 * open.size(), ' ');
    if (link.parent_joint < 0) {
      hand_xml << indent << "<body name=\"hand/" << link.name << "\" " << PoseAttrs(X_GR) << ">\n";
    } else {
      const hand::Joint& j = joints[link.parent_joint];
      close_until(j.parent_link);
      const std::string in(6 + 2 * open.size(), ' ');
      hand_xml << in << "<body name=\"hand/" << link.name << "\" " << PoseAttrs(j.X_PJ) << ">\n";
      if (j.moves()) {
        const int ji = link.parent_joint;
        const bool slide = j.type == hand::Joint::Type::kPrismatic;
        hand_xml << in << "  <joint name=\"hand/" << j.name << "\" type=\""
                 << (slide ? "slide" : "hinge") << "\" axis=\"" << Vec(j.axis_J)
                 << "\" limited=\"true\" range=\"" << Num(j.lower) << " " << Num(j.upper)
                 << "\" armature=\"" << Num(slide ? options.jaw_armature : options.finger_armature)
                 << "\"/>\n";
        key_qpos << Num(start.q[ji]) << " ";
        const bool own_drive = dof_of_joint[ji] >= 0 || (hand.breakaway() && distal_of[ji] >= 0);
        if (own_drive) {
          const bool spread = dof_of_joint[ji] >= 0 && !closes[dof_of_joint[ji]];
          const bool distal = dof_of_joint[ji] < 0;
          double torque = spread   ? options.spread_torque
                          : distal ? options.distal_torque
                                   : options.proximal_torque;
          if (slide) {
            // A jaw's finger: its drive's force, --jaw-force or the URDF's effort limit.
            torque = options.jaw_force > 0 ? options.jaw_force : j.effort;
            if (!(torque > 0)) {
              throw std::invalid_argument("hand '" + hand.name() + "': joint '" + j.name +
                                          "' gives no <limit effort> (N): set the jaw force");
            }
          }
          const double kp = slide ? options.jaw_kp : options.finger_kp;
          const double kv = slide ? options.jaw_kv : options.finger_kv;
          actuators << "    <general name=\"hand/" << j.name << "\" joint=\"hand/" << j.name
                    << "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"" << Num(kp)
                    << "\" biasprm=\"0 " << Num(-kp) << " " << Num(-kv)
                    << "\" forcelimited=\"true\" forcerange=\"" << Num(-torque) << " "
                    << Num(torque) << "\"/>\n";
          key_ctrl << Num(start.q[ji]) << " ";
          out.actuator_start.push_back(start.q[ji]);
          // A finger closes toward its upper limit; a jaw toward its lower one (the pads meet). A
          // distal joint with its own drive closes with its proximal one.
          const bool closing = !spread && (!distal || (dof_of_joint[distal_of[ji]] >= 0 &&
                                                       closes[dof_of_joint[distal_of[ji]]]));
          double closed = !closing ? start.q[ji] : slide ? j.lower : j.upper;
          if (distal && closing) {
            const hand::Joint& proximal = joints[distal_of[ji]];
            closed = std::clamp(j.multiplier * proximal.upper + j.offset, j.lower, j.upper);
          }
          out.actuator_closed.push_back(closed);
          out.actuator_gear.push_back(closing && !slide);
          // The planned value lies between the preshape's and the closed one's (a closing joint
          // only closes); without a plan the fingers close freely to the closed targets.
          out.actuator_contact.push_back(planned
                                             ? std::clamp(plan.q[ji], std::min(start.q[ji], closed),
                                                          std::max(start.q[ji], closed))
                                             : closed);
        } else if (j.mimic_of >= 0) {
          equality << "    <joint joint1=\"hand/" << j.name << "\" joint2=\"hand/"
                   << joints[j.mimic_of].name << "\" polycoef=\"" << Num(j.offset) << " "
                   << Num(j.multiplier) << " 0 0 0\"/>\n";
        }
      }
    }
    open.push_back(static_cast<int>(l));
    for (size_t g = 0; g < link.pieces_L.size(); ++g) {
      const std::string name = "hand/" + link.name + "/" + std::to_string(g);
      // MuJoCo 2.2 collides a box with a cylinder, a cone's mesh or a sphere at one point, so a
      // link's face would touch a curved object at one point where a real finger touches along
      // a line or a patch. So a hand box is also cut into split x split massless boxes across its
      // two longest sides, each touching a curved object on its own; the whole box touches the
      // object's boxes (box-box contacts have several points already) and the obstacles.
      using Touches = internal::PairGeom::Touches;
      const auto* box = std::get_if<model::Box>(&link.pieces_L[g].shape);
      const bool cut = box && options.hand_box_split > 1;
      if (cut) {
        const Eigen::Vector3d size = box->size();
        int order[3] = {0, 1, 2};
        std::stable_sort(order, order + 3, [&](int a, int b) { return size[a] > size[b]; });
        Eigen::Vector3i n(1, 1, 1);
        n[order[0]] = n[order[1]] = options.hand_box_split;
        const Eigen::Vector3d sub = size.cwiseQuotient(n.cast<double>());
        int k = 0;
        for (int a = 0; a < n[0]; ++a) {
          for (int b = 0; b < n[1]; ++b) {
            for (int c = 0; c < n[2]; ++c) {
              Eigen::Isometry3d X_LS = link.pieces_L[g].X_LG;
              X_LS.translation() +=
                  X_LS.linear() *
                  ((Eigen::Vector3d(a, b, c).array() + 0.5).cwiseProduct(sub.array()).matrix() -
                   size / 2);
              const std::string piece = name + "." + std::to_string(k++);
              hand_xml << std::string(6 + 2 * open.size(), ' ')
                       << writer.Geom(piece, model::Box(sub.x(), sub.y(), sub.z()), X_LS,
                                      no_default + " density=\"0\" rgba=\"0.3 0.3 0.3 0.3\"")
                       << "\n";
              hand_geoms.push_back({piece, link.material, false, Touches::kCurved});
            }
          }
        }
      }
      hand_xml << std::string(6 + 2 * open.size(), ' ')
               << writer.Geom(name, link.pieces_L[g].shape, link.pieces_L[g].X_LG,
                              no_default + " density=\"1000\" rgba=\"0.3 0.3 0.3 1\"")
               << "\n";
      hand_geoms.push_back(
          {name, link.material, false, cut ? Touches::kBoxesAndStatics : Touches::kAll});
    }
  }
  close_until(-1);
  world << hand_xml.str() << "    </body>\n";

  // Contact pairs: hand-object, object-static, object-object, hand-static.
  auto pair = [&](const internal::PairGeom& a, const internal::PairGeom& b) {
    const double mu = planning::FrictionCoefficient(a.material, b.material);
    contacts << "    <pair geom1=\"" << a.name << "\" geom2=\"" << b.name << "\" condim=\""
             << (mu > 0 ? 4 : 1) << "\" friction=\"" << Num(std::max(mu, 1e-5)) << " "
             << Num(std::max(mu, 1e-5)) << " " << Num(std::max(options.torsion * mu, 1e-5))
             << " 0.0001 0.0001\"/>\n";
  };
  for (size_t i = 0; i < objects.size(); ++i) {
    for (const auto& og : objects[i]) {
      for (const auto& h : hand_geoms) {
        using Touches = internal::PairGeom::Touches;
        if (h.touches == Touches::kAll || (h.touches == Touches::kCurved) != og.box) pair(h, og);
      }
      for (const auto& s : statics) pair(og, s);
      for (size_t k = i + 1; k < objects.size(); ++k) {
        for (const auto& og2 : objects[k]) pair(og, og2);
      }
    }
  }
  for (const auto& h : hand_geoms) {
    if (h.touches == internal::PairGeom::Touches::kCurved) continue;
    for (const auto& s : statics) pair(h, s);
  }

  std::ostringstream xml;
  xml << "<mujoco model=\"primgrasp\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
      << "  <option timestep=\"" << Num(options.timestep) << "\" gravity=\"" << Vec(gravity_W)
      << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"" << Num(options.impratio)
      << "\" solver=\"Newton\" iterations=\"" << options.iterations
      << "\" tolerance=\"1e-10\" noslip_iterations=\"" << options.noslip_iterations << "\"/>\n"
      << "  <size njmax=\"3000\" nconmax=\"1000\"/>\n";
  if (mesh_count > 0) xml << "  <asset>\n" << assets.str() << "  </asset>\n";
  xml << "  <worldbody>\n"
      << world.str() << "  </worldbody>\n"
      << "  <contact>\n"
      << contacts.str() << "  </contact>\n";
  if (!equality.str().empty()) xml << "  <equality>\n" << equality.str() << "  </equality>\n";
  xml << "  <actuator>\n" << actuators.str() << "  </actuator>\n";
  std::string qpos = key_qpos.str();
  qpos.pop_back();
  std::string ctrl = key_ctrl.str();
  ctrl.pop_back();
  xml << "  <keyframe>\n    <key name=\"start\" qpos=\"" << qpos << "\" ctrl=\"" << ctrl
      << "\"/>\n  </keyframe>\n"
      << "</mujoco>\n";
  out.xml = xml.str();
  return out;
}

}  // namespace physics
