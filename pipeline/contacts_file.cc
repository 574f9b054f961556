// The contacts file of `primgrasp quality` (docs/quality.md has the format).

#include "pipeline/contacts_file.h"

#include <string>

#include "pipeline/json_read.h"

namespace pipeline {

QualityInput ReadContactsFile(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  if (!doc.is_object()) {
    Bad(path, "(top level)", "expected an object with \"contacts\"; got " + Shown(doc));
  }
  CheckKeys(doc, {"contacts", "center", "torque_scale"}, path, "");
  const nlohmann::json& list = Required(doc, "contacts", path, "contacts");
  if (!list.is_array()) {
    Bad(path, "contacts", "expected an array of contacts; got " + Shown(list));
  }
  QualityInput input;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    const nlohmann::json& c = list[i];
    if (!c.is_object()) {
      Bad(path, at, "expected an object with position, normal, friction; got " + Shown(c));
    }
    CheckKeys(c, {"position", "normal", "friction"}, path, at + ".");
    planning::Contact contact;
    contact.p_W = Vector3(Required(c, "position", path, at + ".position"), path, at + ".position");
    contact.nhat_W = Vector3(Required(c, "normal", path, at + ".normal"), path, at + ".normal");
    if (!(contact.nhat_W.norm() > 0)) {
      Bad(path, at + ".normal", "must be non-zero; got " + Shown(c.at("normal")));
    }
    contact.friction =
        Number(Required(c, "friction", path, at + ".friction"), path, at + ".friction");
    if (contact.friction < 0) {
      Bad(path, at + ".friction", "expected a number >= 0; got " + Shown(c.at("friction")));
    }
    input.contacts.push_back(contact);
  }
  if (doc.contains("center")) {
    input.center = Vector3(doc.at("center"), path, "center");
  }
  if (doc.contains("torque_scale")) {
    const double rho = Number(doc.at("torque_scale"), path, "torque_scale");
    if (!(rho > 0)) {
      Bad(path, "torque_scale", "expected a number > 0 (m); got " + Shown(doc.at("torque_scale")));
    }
    input.torque_scale = rho;
  }
  return input;
}

}  // namespace pipeline
