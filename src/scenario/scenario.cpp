#include "scenario/scenario.hpp"

#include <cmath>

namespace mpsoil {

namespace {
nlohmann::json to_json(const params::ParamValues& v) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& key : v.keys()) {
    std::visit([&](const auto& x) { j[key] = x; }, v.get(key));
  }
  return j;
}
}  // namespace

nlohmann::json Scenario::resolved_json() const {
  nlohmann::json j;
  j["name"] = name;
  for (const auto& [section, values] : sections) j[section] = to_json(values);
  // Defaults derived at load time are written out resolved.
  j["simulation"]["gravity"] = std::vector<double>(gravity.begin(), gravity.begin() + dimension);
  j["output"]["frame_interval"] = frame_interval;
  j["mps"]["radius_number_density_m"] = radius_number_density;
  j["mps"]["radius_laplacian_m"] = radius_laplacian;
  for (const auto& m : materials) {
    nlohmann::json jm = to_json(m.model_params);
    jm["model"] = m.model;
    jm.erase("preset");
    j["materials"][m.name] = jm;
  }
  j["bodies"] = nlohmann::json::array();
  for (const auto& b : bodies) {
    nlohmann::json jb;
    jb["name"] = b.name;
    jb["role"] = to_string(b.role);
    jb["shape"] = to_string(b.shape);
    jb["material"] = materials.at(b.material).name;
    auto vec = [&](const Vec3& v) { return std::vector<double>(v.begin(), v.begin() + dimension); };
    if (b.shape == ShapeKind::Box) {
      jb["min"] = vec(b.min);
      jb["max"] = vec(b.max);
    } else if (b.shape == ShapeKind::Mesh) {
      jb["file"] = b.mesh_file_given;
      jb["file_resolved"] = b.mesh->file.string();
      jb["unit_m"] = b.mesh_transform.unit;
      jb["scale"] = b.mesh_transform.scale;
      jb["rotation"] = std::vector<double>(b.mesh_transform.rotation_deg.begin(), b.mesh_transform.rotation_deg.end());
      jb["translation"] = vec(b.mesh_transform.translation);
      jb["allow_open_mesh"] = b.mesh->allow_open;
      jb["triangles"] = b.mesh->mesh.triangles.size();
      jb["bounds_min"] = vec(b.mesh->lo);
      jb["bounds_max"] = vec(b.mesh->hi);
    } else {
      jb["center"] = vec(b.center);
      jb["radius"] = b.radius;
      if (b.shape == ShapeKind::Cylinder) {
        jb["height"] = b.height;
        jb["axis"] = std::string(1, static_cast<char>('x' + b.axis));
      }
    }
    if (b.role != BodyRole::Fluid) {
      jb["wall"] = b.wall_form == WallForm::Solid ? "solid" : "container";
      jb["open_faces_mask"] = b.open_faces;
      jb["wall_layers"] = b.wall_layers;
      jb["dummy_layers"] = b.dummy_layers;
    }
    jb["velocity"] = vec(b.velocity);
    if (!b.motion.empty()) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& k : b.motion) {
        std::vector<double> row{k.time};
        for (int a = 0; a < dimension; ++a) row.push_back(k.velocity[a]);
        rows.push_back(row);
      }
      jb["motion"] = rows;
    }
    j["bodies"].push_back(jb);
  }
  auto vec = [&](const Vec3& v) { return std::vector<double>(v.begin(), v.begin() + dimension); };
  // Written only when present, so that the fingerprint of a scenario
  // without them (and the checkpoints that carry it) stays as it was.
  if (!inlets.empty()) {
    j["inlets"] = nlohmann::json::array();
    for (const auto& in : inlets) {
      nlohmann::json ji;
      ji["name"] = in.name;
      ji["material"] = materials.at(in.material).name;
      ji["center"] = vec(in.center);
      ji["direction"] = vec(in.direction);
      ji["diameter"] = in.diameter;
      if (in.speed_table.empty()) {
        ji["speed"] = in.speed;
      } else {
        nlohmann::json rows = nlohmann::json::array();
        for (const auto& row : in.speed_table) rows.push_back(std::vector<double>{row[0], row[1]});
        ji["speed_table"] = rows;
      }
      ji["start_time"] = in.start_time;
      if (std::isfinite(in.end_time)) ji["end_time"] = in.end_time;
      ji["buffer_length_m"] = in.buffer_length;
      j["inlets"].push_back(ji);
    }
  }
  if (!outlets.empty()) {
    j["outlets"] = nlohmann::json::array();
    for (const auto& out : outlets)
      j["outlets"].push_back({{"name", out.name}, {"min", vec(out.min)}, {"max", vec(out.max)}});
  }
  return j;
}

Domain domain_of(const Scenario& sc) {
  Domain d;
  d.lo = sc.domain.min;
  d.hi = sc.domain.max;
  d.periodic = sc.domain.periodic;
  return d;
}

MpsConstants make_mps_constants(const Scenario& sc) {
  return make_mps_constants(sc.dimension, sc.spacing, sc.radius_number_density, sc.radius_laplacian);
}

}  // namespace mpsoil
