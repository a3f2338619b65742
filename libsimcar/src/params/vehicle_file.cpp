// Vehicle files: see simcar/params/vehicle_file.hpp.
#include "simcar/params/vehicle_file.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/io/files.hpp"
#include "simcar/io/json.hpp"

namespace simcar {

using nlohmann::ordered_json;

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& message, const std::string& source) {
  throw InputError(key, message + " (in vehicle file " + source + ")");
}

VehicleParams from_json(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) fail("(document)", "expected an object of vehicle parameters, got " + io::brief(doc), source);
  VehicleParams p;
  std::set<std::string> known;
  visit_fields(p, [&](const char* name, double& field, const char* unit, double lo, double hi) {
    known.insert(name);
    const auto it = doc.find(name);
    if (it == doc.end()) fail(name, "missing: a vehicle file must give every field", source);
    if (!it->is_number()) fail(name, "expected a number, got " + io::brief(*it), source);
    field = it->get<double>();
    try {
      require_in_range(name, field, lo, hi, unit);
    } catch (const InputError& e) {
      fail(name, std::string(e.what()).substr(std::string(name).size() + 2), source);
    }
  });
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (known.count(it.key()) == 0) fail(it.key(), "unknown key (the keys are the fields of VehicleParams)", source);
  try {
    validate(p);  // the relations between fields
  } catch (const InputError& e) {
    throw InputError(e.field(),
                     std::string(e.what()).substr(e.field().size() + 2) + " (in vehicle file " + source + ")");
  }
  return p;
}

}  // namespace

VehicleParams parse_vehicle(const std::string& json_text, const std::string& source) {
  // the strict reader of every input file: nesting bounded, a duplicate key refused
  return from_json(io::parse_json_strict(json_text, "vehicle file " + source), source);
}

VehicleParams load_vehicle_file(const std::string& path) {
  // a regular file of reasonable size only (a device or pipe would be read without end)
  return parse_vehicle(io::read_input_file(path, "vehicle file", 1u << 20), path);
}

std::string vehicle_to_json(const VehicleParams& p, int indent) {
  ordered_json doc = ordered_json::object();
  VehicleParams copy = p;
  visit_fields(copy, [&](const char* name, double& v, const char*, double, double) { doc[name] = v; });
  return doc.dump(indent) + "\n";
}

}  // namespace simcar
