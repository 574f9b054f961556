#include "pipeline/grasps_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "pipeline/json_read.h"

namespace pipeline {

GraspsFile ReadGraspsFile(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  if (!doc.is_object()) Bad(path, "(top level)", "expected an object; got " + Shown(doc));
  const std::string format = String(Required(doc, "format", path, "format"), path, "format");
  if (format != "primgrasp-grasps-1") {
    Bad(path, "format", "expected \"primgrasp-grasps-1\"; got " + Shown(doc.at("format")));
  }
  GraspsFile f;
  f.frame = doc.contains("frame") ? String(doc.at("frame"), path, "frame") : "world";
  f.hand = String(Required(doc, "hand", path, "hand"), path, "hand");
  const nlohmann::json& objects = Required(doc, "objects", path, "objects");
  if (!objects.is_array()) Bad(path, "objects", "expected an array; got " + Shown(objects));
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string at = "objects[" + std::to_string(i) + "]";
    ListedObject o;
    o.name = String(Required(objects[i], "name", path, at + ".name"), path, at + ".name");
    const nlohmann::json& grasps = Required(objects[i], "grasps", path, at + ".grasps");
    if (!grasps.is_array()) Bad(path, at + ".grasps", "expected an array; got " + Shown(grasps));
    for (size_t k = 0; k < grasps.size(); ++k) {
      const std::string g = at + ".grasps[" + std::to_string(k) + "]";
      const nlohmann::json& j = grasps[k];
      ListedGrasp lg;
      const double rank = Number(Required(j, "rank", path, g + ".rank"), path, g + ".rank");
      // Range first: converting a double past int's range to int is undefined.
      if (!(rank >= 1 && rank <= std::numeric_limits<int>::max()) || rank != std::floor(rank)) {
        Bad(path, g + ".rank", "expected a whole number >= 1; got " + Shown(j.at("rank")));
      }
      lg.rank = static_cast<int>(rank);
      lg.candidate.preshape =
          String(Required(j, "preshape", path, g + ".preshape"), path, g + ".preshape");
      if (j.contains("primitive"))
        lg.candidate.primitive = String(j.at("primitive"), path, g + ".primitive");
      if (j.contains("rule")) lg.candidate.rule = String(j.at("rule"), path, g + ".rule");
      if (j.contains("opening")) {
        lg.candidate.opening = Number(j.at("opening"), path, g + ".opening");
        if (!(lg.candidate.opening >= 0)) {
          Bad(path, g + ".opening", "expected a width >= 0 (m); got " + Shown(j.at("opening")));
        }
      }
      lg.candidate.X_WH_start =
          Pose(Required(j, "start_pose", path, g + ".start_pose"), path, g + ".start_pose");
      if (j.contains("dofs")) {
        const nlohmann::json& dofs = j.at("dofs");
        if (!dofs.is_array()) Bad(path, g + ".dofs", "expected an array; got " + Shown(dofs));
        Eigen::VectorXd q(static_cast<Eigen::Index>(dofs.size()));
        for (size_t d = 0; d < dofs.size(); ++d) {
          q[static_cast<Eigen::Index>(d)] =
              Number(dofs[d], path, g + ".dofs[" + std::to_string(d) + "]");
        }
        lg.dofs = q;
      }
      o.grasps.push_back(lg);
    }
    f.objects.push_back(std::move(o));
  }
  return f;
}

}  // namespace pipeline
