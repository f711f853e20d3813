// YAML config trees as JSON (for manifests): plain scalars become numbers, booleans or null where they
// read as such, quoted scalars stay strings; maps as objects (keys sorted).
#ifndef NF_EXPERIMENTS_YAML_JSON_H_
#define NF_EXPERIMENTS_YAML_JSON_H_

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

namespace nf {

nlohmann::json YamlToJson(const YAML::Node& node);

}  // namespace nf

#endif  // NF_EXPERIMENTS_YAML_JSON_H_
