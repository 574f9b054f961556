#include "physics/grasp_simulation.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace physics {
namespace internal {

// MuJoCo's XML loader keeps global state (the last model parsed, for mj_saveLastXML).
std::mutex& LoadMutex() {
  static std::mutex m;
  return m;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> LoadModel(const std::string& xml) {
  // mjVFS holds 2000 file names of 1000 bytes: too large for a thread's stack.
  auto vfs = std::make_unique<mjVFS>();
  char error[1000] = "";
  mjModel* m = nullptr;
  {
    std::lock_guard<std::mutex> lock(LoadMutex());
    // A warning (e.g. a diverging step) is counted in mjData::warning, which the simulation reads;
    // MuJoCo's default handler would also append it to MUJOCO_LOG.TXT in the working folder.
    mju_user_warning = [](const char*) {};
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), "grasp.xml", static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("MuJoCo: cannot hold the model in its virtual file system");
    }
    const int i = mj_findFileVFS(vfs.get(), "grasp.xml");
    std::memcpy(vfs->filedata[i], xml.data(), xml.size());
    m = mj_loadXML("grasp.xml", vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
  }
  if (!m) throw std::runtime_error(std::string("MuJoCo cannot load the grasp's model: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

int Id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model: no '" + name + "'");
  return id;
}

Eigen::Isometry3d BodyPose(const mjData* d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = d->xpos[3 * body + r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
  }
  return X;
}

}  // namespace internal

SimulationResult SimulateGrasp(const MjcfScene& scene, const PhysicsOptions& options,
                               const std::optional<std::string>& target) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("PhysicsOptions: " + error);
  auto model = internal::LoadModel(scene.xml);
  mjModel* m = model.get();
  std::unique_ptr<mjData, internal::DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  mj_resetDataKeyframe(m, d, internal::Id(m, mjOBJ_KEY, "start"));
  mj_forward(m, d);

  // The carrier's servo along G's z also holds the hand's weight.
  const int carrier = internal::Id(m, mjOBJ_BODY, "hand/carrier");
  const int palm_body = carrier + 1;  // the root link's body, the carrier's only child
  int slide_act[3], slide_qpos[3];
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    slide_act[a] = internal::Id(m, mjOBJ_ACTUATOR, std::string("hand/") + axes[a]);
    slide_qpos[a] = m->jnt_qposadr[internal::Id(m, mjOBJ_JOINT, std::string("hand/") + axes[a])];
  }
  m->actuator_biasprm[slide_act[2] * mjNBIAS] =
      m->body_subtreemass[carrier] * std::sqrt(mju_dot3(m->opt.gravity, m->opt.gravity));

  if (m->nu != 3 + static_cast<int>(scene.actuator_start.size()) ||
      scene.actuator_contact.size() != scene.actuator_start.size() ||
      scene.actuator_closed.size() != scene.actuator_start.size() ||
      scene.actuator_gear.size() != scene.actuator_start.size()) {
    throw std::runtime_error("MuJoCo model: the actuators are not the scene's");
  }

  std::vector<int> hand_body(m->nbody, 0), object_of_body(m->nbody, -1);
  for (int b = 0; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    if (name && std::strncmp(name, "hand/", 5) == 0) hand_body[b] = 1;
  }
  std::vector<int> object_body;
  for (size_t o = 0; o < scene.object_names.size(); ++o) {
    const int b = internal::Id(m, mjOBJ_BODY, "object/" + scene.object_names[o]);
    object_body.push_back(b);
    object_of_body[b] = static_cast<int>(o);
  }
  // Hand contacts per object (index); returns whether the hand touches anything.
  std::vector<int> touches;
  auto hand_contacts = [&] {
    bool any = false;
    touches.assign(object_body.size(), 0);
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > 0) continue;
      const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
      if (!hand_body[b1] && !hand_body[b2]) continue;
      any = true;
      const int other = hand_body[b1] ? b2 : b1;
      if (object_of_body[other] >= 0) ++touches[object_of_body[other]];
    }
    return any;
  };

  Eigen::Vector3d offset_G = Eigen::Vector3d::Zero();
  // The finger targets: closing 0 -> 1 takes them from the preshape to the planned grasp, then
  // squeezing 0 -> 1 from there to the closed targets.
  double closing = 0, squeezing = 0;
  SimulationResult result;
  int judged = -1;
  Eigen::Isometry3d X_HO_ref = Eigen::Isometry3d::Identity();
  std::string phase = "settle";
  // The closing joints' gears: each holds the furthest its joint has closed since the fingers
  // began to close (hold_q), resisting an opening load up to gear_hold_torque.
  std::vector<int> gear_qpos, gear_dof;
  std::vector<double> hold_q;
  for (size_t u = 0; u < scene.actuator_start.size(); ++u) {
    if (!scene.actuator_gear[u]) continue;  // the spread holds its preshape; a jaw is force-driven
    const int joint = m->actuator_trnid[2 * (3 + static_cast<int>(u))];
    gear_qpos.push_back(m->jnt_qposadr[joint]);
    gear_dof.push_back(m->jnt_dofadr[joint]);
    hold_q.push_back(-mjMAXVAL);
  }
  bool gears_hold = false;
  auto step = [&] {
    for (int a = 0; a < 3; ++a) d->ctrl[slide_act[a]] = offset_G[a];
    for (size_t k = 0; k < gear_dof.size() && gears_hold; ++k) {
      const double q = d->qpos[gear_qpos[k]];
      hold_q[k] = std::max(hold_q[k], q);
      const double hold =
          options.gear_hold_kp * (hold_q[k] - q) - options.gear_hold_kv * d->qvel[gear_dof[k]];
      d->qfrc_applied[gear_dof[k]] =
          q < hold_q[k] ? std::clamp(hold, 0.0, options.gear_hold_torque) : 0.0;
    }
    for (size_t u = 0; u < scene.actuator_start.size(); ++u) {
      const double contact =
          scene.actuator_start[u] + closing * (scene.actuator_contact[u] - scene.actuator_start[u]);
      d->ctrl[3 + u] = contact + squeezing * (scene.actuator_closed[u] - scene.actuator_contact[u]);
    }
    mj_step(m, d);
    if (d->warning[mjWARN_BADQACC].number > 0) result.unstable = true;
    if (judged < 0 || result.unstable) return;
    const Eigen::Isometry3d X_HO =
        internal::BodyPose(d, palm_body).inverse() * internal::BodyPose(d, object_body[judged]);
    const Eigen::Isometry3d X_ref_now = X_HO_ref.inverse() * X_HO;
    const double moved = X_ref_now.translation().norm();
    const double turned = Eigen::AngleAxisd(X_ref_now.linear()).angle() * 180 / M_PI;
    result.slip = std::max(result.slip, moved);
    result.slip_deg = std::max(result.slip_deg, turned);
    if (!result.lost_at && (moved > options.held_distance || turned > options.held_angle_deg)) {
      result.lost_at = d->time;
      result.phase = phase;
    }
  };
  auto steps = [&](double seconds) {
    return static_cast<int>(std::lround(seconds / options.timestep));
  };

  for (int i = steps(options.settle_time); i > 0; --i) step();
  // Approach along z_H until the hand touches an object or an obstacle.
  phase = "approach";
  const Eigen::Vector3d start_G(d->qpos[slide_qpos[0]], d->qpos[slide_qpos[1]],
                                d->qpos[slide_qpos[2]]);
  const double dx = options.approach_speed * options.timestep;
  for (double travel = 0; travel < options.max_travel && !result.unstable; travel += dx) {
    offset_G = start_G + (travel + dx) * scene.approach_G;
    step();
    if (hand_contacts()) {
      // Geom names are "object/<name>/<primitive>", "obstacle/<name>/<primitive>" or "table".
      for (int i = 0; i < d->ncon && !result.stopped_by; ++i) {
        const mjContact& c = d->contact[i];
        // A contact of the hand with something else (not an object resting on the table).
        const bool hand1 = hand_body[m->geom_bodyid[c.geom1]];
        const bool hand2 = hand_body[m->geom_bodyid[c.geom2]];
        if (c.dist > 0 || hand1 == hand2) continue;
        const int g = hand1 ? c.geom2 : c.geom1;
        const std::string name = mj_id2name(m, mjOBJ_GEOM, g);
        const size_t a = name.find('/'), b = name.find('/', a + 1);
        result.stopped_by = a == std::string::npos ? name : name.substr(a + 1, b - a - 1);
      }
      break;
    }
  }
  for (int a = 0; a < 3; ++a) offset_G[a] = d->qpos[slide_qpos[a]];
  // Close, then squeeze.
  phase = "close";
  gears_hold = options.gear_hold_torque > 0;
  const int close_steps = std::max(1, steps(options.close_time));
  for (int i = 1; i <= close_steps; ++i) {
    closing = static_cast<double>(i) / close_steps;
    step();
  }
  const int squeeze_steps = steps(options.squeeze_time);
  squeezing = squeeze_steps > 0 ? 0 : 1;
  for (int i = 1; i <= squeeze_steps; ++i) {
    squeezing = static_cast<double>(i) / squeeze_steps;
    step();
  }
  hand_contacts();
  for (int u = 3; u < m->nu; ++u) {
    result.closed_joints.push_back(d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * u]]]);
  }
  if (target) {
    for (size_t o = 0; o < scene.object_names.size(); ++o) {
      if (scene.object_names[o] == *target) judged = static_cast<int>(o);
    }
  }
  if (judged < 0) {
    for (size_t o = 0; o < touches.size(); ++o) {
      if (touches[o] > 0 && (judged < 0 || touches[o] > touches[judged]))
        judged = static_cast<int>(o);
    }
  }
  if (judged >= 0) {
    result.object = scene.object_names[judged];
    result.contacts = touches[judged];
    X_HO_ref =
        internal::BodyPose(d, palm_body).inverse() * internal::BodyPose(d, object_body[judged]);
  }
  // Lift along G's z with a cosine profile, hold, shake along x, y, z in turn, hold.
  phase = "lift";
  const Eigen::Vector3d base_G = offset_G;
  const int lift_steps = std::max(1, steps(options.lift_time));
  for (int i = 1; i <= lift_steps; ++i) {
    const double s = static_cast<double>(i) / lift_steps;
    offset_G.z() = base_G.z() + options.lift_height * (1 - std::cos(M_PI * s)) / 2;
    step();
  }
  phase = "hold";
  for (int i = steps(options.hold_time); i > 0; --i) step();
  phase = "shake";
  const Eigen::Vector3d lifted_G = offset_G;
  const int shake_steps = steps(options.shake_cycles / options.shake_frequency);
  for (int a = 0; a < 3; ++a) {
    for (int i = 1; i <= shake_steps; ++i) {
      const double t = i * options.timestep;
      offset_G = lifted_G;
      offset_G[a] +=
          options.shake_amplitude / 2 * (1 - std::cos(2 * M_PI * options.shake_frequency * t));
      step();
    }
  }
  offset_G = lifted_G;
  phase = "end";
  for (int i = steps(options.hold_time); i > 0; --i) step();

  result.simulated = d->time;
  if (judged < 0 || result.contacts == 0) {
    result.held = false;
    if (!result.lost_at) {
      result.phase = "close";
      result.lost_at = options.settle_time;  // never grasped
    }
  } else {
    result.held = !result.lost_at && !result.unstable;
  }
  if (result.unstable) result.held = false;
  return result;
}

}  // namespace physics
