#include "nf/control/plant_registry.h"

#include <algorithm>

#include "config_util.h"
#include "nf/control/electro_hydraulic_plant.h"
#include "nf/control/simple_plant.h"
#include "nf/core/check.h"

namespace nf {
namespace {
using control_internal::FailFromIsValid;

#define NF_READ_FIELD(reader, config, field) (reader)->Read(#field, &(config).field)

void ReadElectroHydraulic(YamlReader* r, ElectroHydraulicParams* p) {
  std::string mechanism = DeadZoneMechanismToString(p->dead_zone_mechanism);
  r->ReadChoice("dead_zone_mechanism", {"flow_cutoff", "load_pressure"}, &mechanism);
  StringToDeadZoneMechanism(mechanism, &p->dead_zone_mechanism);
  NF_READ_FIELD(r, *p, flow_cutoff_lower_rpm);
  NF_READ_FIELD(r, *p, flow_cutoff_upper_rpm);
  NF_READ_FIELD(r, *p, motor_inertia);
  NF_READ_FIELD(r, *p, motor_viscous_friction);
  NF_READ_FIELD(r, *p, current_loop_time_constant);
  NF_READ_FIELD(r, *p, torque_limit);
  NF_READ_FIELD(r, *p, speed_limit_rpm);
  NF_READ_FIELD(r, *p, speed_kp);
  NF_READ_FIELD(r, *p, speed_ki);
  NF_READ_FIELD(r, *p, anti_windup_time_constant);
  NF_READ_FIELD(r, *p, pump_displacement);
  NF_READ_FIELD(r, *p, pump_efficiency_hm);
  NF_READ_FIELD(r, *p, leakage_coefficient);
  NF_READ_FIELD(r, *p, relief_pressure);
  NF_READ_FIELD(r, *p, relief_conductance);
  NF_READ_FIELD(r, *p, line_volume);
  NF_READ_FIELD(r, *p, bulk_modulus);
  NF_READ_FIELD(r, *p, bore_diameter);
  NF_READ_FIELD(r, *p, rod_diameter);
  NF_READ_FIELD(r, *p, piston_mass);
  NF_READ_FIELD(r, *p, load_mass);
  NF_READ_FIELD(r, *p, gravity_load);
  NF_READ_FIELD(r, *p, static_friction);
  NF_READ_FIELD(r, *p, coulomb_friction);
  NF_READ_FIELD(r, *p, stribeck_velocity);
  NF_READ_FIELD(r, *p, viscous_friction);
  NF_READ_FIELD(r, *p, stroke);
  NF_READ_FIELD(r, *p, end_stop_stiffness);
  NF_READ_FIELD(r, *p, end_stop_damping);
  NF_READ_FIELD(r, *p, stick_velocity);
  NF_READ_FIELD(r, *p, initial_position);
  NF_READ_FIELD(r, *p, integration_step);
}

void ReadSimple(YamlReader* r, SimplePlantParams* p) {
  NF_READ_FIELD(r, *p, motor_time_constant);
  NF_READ_FIELD(r, *p, speed_limit_rpm);
  NF_READ_FIELD(r, *p, dead_zone_lower_rpm);
  NF_READ_FIELD(r, *p, dead_zone_upper_rpm);
  NF_READ_FIELD(r, *p, backlash_width_rpm);
  NF_READ_FIELD(r, *p, gain_positive);
  NF_READ_FIELD(r, *p, gain_negative);
  NF_READ_FIELD(r, *p, velocity_time_constant);
  NF_READ_FIELD(r, *p, stroke);
  NF_READ_FIELD(r, *p, initial_position);
  NF_READ_FIELD(r, *p, integration_step);
}

// The row's reader: reads the parameters with `read`, checks them, and names the plant.
template <typename PlantT>
std::function<PlantConfig(YamlReader*)> Reader(const char* name,
                                               void (*read)(YamlReader*, typename PlantT::Params*)) {
  return [name, read](YamlReader* r) {
    typename PlantT::Params params;
    read(r, &params);
    std::string error;
    if (!params.IsValid(&error)) FailFromIsValid(r, error);
    return PlantConfig::Of<PlantT>(name, params);
  };
}

// The plant of a config without `model`.
constexpr const char* kDefaultPlant = "electro_hydraulic";

// Keep this list sorted alphabetically.
const std::vector<PlantEntry>& Table() {
  static const std::vector<PlantEntry> table = {
      {"electro_hydraulic",
       "the physical rig: PI speed drive, pump, lines, single-rod piston with friction",
       Reader<ElectroHydraulicPlant>("electro_hydraulic", ReadElectroHydraulic)},
      {"simple",
       "block-diagram stand-in: motor lag, backlash, asymmetric dead zone, piston lag",
       Reader<SimplePlant>("simple", ReadSimple)},
  };
  return table;
}

// The entries searched for a name: the extra ones first, then the table.
std::vector<const PlantEntry*> Entries(const std::vector<PlantEntry>* extra) {
  std::vector<const PlantEntry*> entries;
  if (extra != nullptr) {
    for (const PlantEntry& e : *extra) entries.push_back(&e);
  }
  for (const PlantEntry& e : Table()) entries.push_back(&e);
  return entries;
}

std::vector<std::string> Names(const std::vector<PlantEntry>* extra) {
  std::vector<std::string> names;
  for (const PlantEntry* e : Entries(extra)) names.push_back(e->name);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

const PlantEntry* Find(const std::string& name, const std::vector<PlantEntry>* extra) {
  for (const PlantEntry* e : Entries(extra)) {
    if (e->name == name) return e;
  }
  return nullptr;
}
}  // namespace

PlantConfig::PlantConfig() : PlantConfig(Of<ElectroHydraulicPlant>(kDefaultPlant)) {}

const std::vector<PlantEntry>& AvailablePlants() { return Table(); }

std::string PlantNamesList(const std::vector<PlantEntry>* extra_plants) {
  std::string list;
  for (const std::string& name : Names(extra_plants)) list += (list.empty() ? "" : ", ") + name;
  return list;
}

PlantConfig ReadPlantConfig(YamlReader* reader, const std::vector<PlantEntry>* extra_plants) {
  std::string model = kDefaultPlant;
  reader->ReadChoice("model", Names(extra_plants), &model);
  return Find(model, extra_plants)->read(reader);
}

PlantConfig DefaultPlantConfig(const std::string& model, const std::vector<PlantEntry>* extra_plants) {
  const PlantEntry* entry = Find(model, extra_plants);
  NF_THROW_UNLESS(entry != nullptr,
                  "unknown plant '" << model << "'; valid plants: " << PlantNamesList(extra_plants));
  YamlReader defaults(YAML::Node(YAML::NodeType::Map), "(defaults)");
  return entry->read(&defaults);
}

std::unique_ptr<Plant> MakePlant(const PlantConfig& config) { return config.Make(); }

}  // namespace nf
