#include "pmd_io.hpp"

#include <cmath>
#include <cstdint>

namespace handplan::io {

PublishedPmd read_published_pmd(JsonObject& pmd, const RobotModel& robot) {
  PublishedPmd out;
  pmd.string_or("source", "");
  const auto& coords = pmd.at("coordinates");
  if (!coords.is_array() || coords.empty()) pmd.fail("coordinates", "a non-empty array of coordinate names");
  if (coords.size() > static_cast<std::size_t>(kMaxPmdDims)) {
    pmd.fail_capacity("coordinates", "at most " + std::to_string(kMaxPmdDims) + " coordinates (kMaxPmdDims), got " +
                                         std::to_string(coords.size()));
  }
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const auto& c = coords[i];
    const std::string key = "coordinates[" + std::to_string(i) + "]";
    if (!c.is_string()) pmd.fail(key, "a coordinate name (a string)");
    check_name(c.get<std::string>(), pmd.file(), pmd.path(key));
    for (const auto& earlier : out.coordinates) {
      if (earlier == c.get<std::string>()) pmd.fail(key, "a name no other coordinate has; " + printable(earlier) + " is taken");
    }
    out.coordinates.push_back(c.get<std::string>());
  }
  const std::size_t h = out.coordinates.size();
  const auto& flip = pmd.at("kautham_flip");
  if (!flip.is_array() || flip.size() != h) pmd.fail("kautham_flip", "one true/false per coordinate");
  for (const auto& f : flip) {
    if (!f.is_boolean()) pmd.fail("kautham_flip", "true or false per coordinate");
    out.kautham_flip.push_back(f.get<bool>());
  }
  out.kautham_mean = pmd.numbers("kautham_mean", h);
  for (double b : out.kautham_mean) {
    if (!(b >= 0.0 && b <= 1.0)) pmd.fail("kautham_mean", "normalized means, each in [0, 1]");
  }
  const auto& published = pmd.at("published");
  if (!published.is_array() || published.empty() || published.size() > h) {
    pmd.fail("published", "an array of 1 to " + std::to_string(h) + " published PMD columns");
  }
  for (std::size_t i = 0; i < published.size(); ++i) {
    JsonObject col(published[i], pmd.file(), pmd.path("published[" + std::to_string(i) + "]"));
    const std::int64_t idx = col.integer("pca_index", 1, static_cast<std::int64_t>(h));
    if (!out.pca_index.empty() && idx <= out.pca_index.back()) col.fail("pca_index", "indices in increasing order");
    out.pca_index.push_back(static_cast<int>(idx));
    const double s = col.number("eig_value");
    if (!(s > 0.0)) col.fail("eig_value", "a positive full box side");
    out.eig_value.push_back(s);
    out.columns.push_back(col.numbers("column", h));
    col.reject_unknown_keys();
  }
  (void)robot;
  return out;
}

static void load_map(JsonObject& pmd, const PublishedPmd& pub, RobotModel& robot) {
  PmdModel& m = robot.pmd;
  const auto& map = pmd.at("map");
  if (!map.is_array() || map.size() != static_cast<std::size_t>(kHandDofs)) {
    pmd.fail("map", "one entry per hand DOF (" + std::to_string(kHandDofs) + ")");
  }
  for (std::size_t i = 0; i < map.size(); ++i) {
    JsonObject e(map[i], pmd.file(), pmd.path("map[" + std::to_string(i) + "]"));
    const std::string dof = e.string("dof");
    const int d = find_dof(robot, dof.c_str()) - robot.arm_dofs;
    if (d < 0 || d != static_cast<int>(i)) {
      e.fail("dof", "hand DOF number " + std::to_string(i) + " in 'dofs' order ('" +
                        std::string(robot.dofs[static_cast<std::size_t>(robot.arm_dofs) + i].name.c_str()) + "')");
    }
    const auto* c = e.find("coordinate");
    int coord = -1;
    if (c == nullptr) e.fail("coordinate", "a coordinate name or null (the DOF is held at 'offset')");
    if (!c->is_null()) {
      if (!c->is_string()) e.fail("coordinate", "a coordinate name or null");
      for (std::size_t k = 0; k < pub.coordinates.size(); ++k) {
        if (pub.coordinates[k] == c->get<std::string>()) coord = static_cast<int>(k);
      }
      if (coord < 0) e.fail("coordinate", "one of 'coordinates'; '" + c->get<std::string>() + "' is not");
    }
    m.coordinate[i] = coord;
    m.gain[i] = e.number_or("gain", coord >= 0 ? 1.0 : 0.0);
    m.offset[i] = e.number_or("offset", 0.0);
    if (coord >= 0 && m.gain[i] == 0.0) e.fail("gain", "a non-zero gain for a mapped DOF");
    e.reject_unknown_keys();
  }
}

}  // namespace handplan::io

namespace handplan::io {

void load_pmd(JsonObject& pmd, RobotModel& robot) {
  const PublishedPmd pub = read_published_pmd(pmd, robot);
  load_map(pmd, pub, robot);
  PmdPublishedData data;
  const int h = static_cast<int>(pub.coordinates.size());
  const int k = static_cast<int>(pub.columns.size());
  data.dims = h;
  data.published = k;
  data.mean.resize(h);
  data.columns.resize(h, k);
  data.full_side.resize(k);
  for (int i = 0; i < h; ++i) {
    data.mean[i] = pub.kautham_mean[static_cast<std::size_t>(i)];
    data.flip[static_cast<std::size_t>(i)] = pub.kautham_flip[static_cast<std::size_t>(i)];
  }
  for (int j = 0; j < k; ++j) {
    data.full_side[j] = pub.eig_value[static_cast<std::size_t>(j)];
    data.pca_index[static_cast<std::size_t>(j)] = pub.pca_index[static_cast<std::size_t>(j)];
    for (int i = 0; i < h; ++i) data.columns(i, j) = pub.columns[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
  }
  for (std::size_t d = 0; d < static_cast<std::size_t>(kHandDofs); ++d) {
    data.map.coordinate[d] = robot.pmd.coordinate[d];
    data.map.gain[d] = robot.pmd.gain[d];
    data.map.offset[d] = robot.pmd.offset[d];
  }
  PmdBuildReport report;
  const Status st = pmd_model_from_published(data, robot.pmd, &report);
  if (st != Status::Ok) {
    pmd.fail("published", std::string("published columns that are unit and orthogonal within 1e-3, a complete map, "
                                      "positive sides (building the model said ") + status_name(st) +
                              ", deviation " + std::to_string(report.max_published_deviation) + ")");
  }
  pmd.reject_unknown_keys();
}

}  // namespace handplan::io
