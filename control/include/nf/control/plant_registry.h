// Plants by name: the `plant:` map of a config, `model: NAME` plus that plant's parameters, read through
// one explicit, alphabetically sorted {name, description, reader} table (plant_registry.cc).
//
//   nf::YamlReader plant(YAML::Load("{model: simple, stroke: 0.3}"), "loop.yaml");
//   nf::PlantConfig config = nf::ReadPlantConfig(&plant);   // the plant's name and typed parameters
//   std::unique_ptr<nf::Plant> p = config.Make();           // a SimplePlant
//
// A PlantConfig is a value: the plant's name, its parameter struct, how to build the plant and the
// closed loop's sample loop compiled for the plant's type (sample_loop.h). The closed-loop harness uses
// only this interface.
//
// Adding a plant: write the plant (a final class deriving from Plant, with `using Params = ...` naming
// its parameter struct, a constructor from it, and a Params with the fields stroke, initial_position
// and integration_step [m, m, s] and IsValid(std::string*)), then add one row to the table in
// plant_registry.cc. Tests and other programs may pass extra entries (`extra_plants`) instead.
#ifndef NF_CONTROL_PLANT_REGISTRY_H_
#define NF_CONTROL_PLANT_REGISTRY_H_

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nf/control/plant.h"
#include "nf/control/sample_loop.h"
#include "nf/core/yaml_reader.h"

namespace nf {

class PlantConfig {
 public:
  // The default plant (electro_hydraulic) with its default parameters.
  PlantConfig();
  // The plant PlantT called `model` with `params` (see "Adding a plant" above).
  template <typename PlantT>
  static PlantConfig Of(std::string model, const typename PlantT::Params& params = {});

  PlantConfig(const PlantConfig& other) : model_(other.model_), holder_(other.holder_->Clone()) {}
  PlantConfig& operator=(const PlantConfig& other) {
    if (this != &other) {
      model_ = other.model_;
      holder_ = other.holder_->Clone();
    }
    return *this;
  }

  // The table name ("electro_hydraulic", "simple", ...).
  const std::string& model() const { return model_; }
  // The parameters of a PlantT; std::logic_error if this config is another plant.
  template <typename PlantT>
  const typename PlantT::Params& params() const;
  template <typename PlantT>
  typename PlantT::Params& mutable_params();

  // Builds the plant. Throws InputError if the parameters are invalid.
  std::unique_ptr<Plant> Make() const { return holder_->Make(); }
  // The sample loop compiled for this plant's type; it accepts the plants Make() builds.
  SampleLoop sample_loop() const { return holder_->sample_loop(); }

  // Stroke [m], initial piston position [m] and integration step [s] of the parameters.
  double stroke() const { return holder_->stroke(); }
  double initial_position() const { return holder_->initial_position(); }
  double integration_step() const { return holder_->integration_step(); }
  void set_stroke(double stroke) { holder_->set_stroke(stroke); }
  void set_initial_position(double position) { holder_->set_initial_position(position); }

 private:
  struct Holder {
    virtual ~Holder() = default;
    virtual std::unique_ptr<Holder> Clone() const = 0;
    virtual std::unique_ptr<Plant> Make() const = 0;
    virtual SampleLoop sample_loop() const = 0;
    virtual double stroke() const = 0;
    virtual double initial_position() const = 0;
    virtual double integration_step() const = 0;
    virtual void set_stroke(double stroke) = 0;
    virtual void set_initial_position(double position) = 0;
  };
  template <typename PlantT>
  struct TypedHolder final : Holder {
    explicit TypedHolder(const typename PlantT::Params& p) : params(p) {}
    std::unique_ptr<Holder> Clone() const override { return std::make_unique<TypedHolder>(params); }
    std::unique_ptr<Plant> Make() const override { return std::make_unique<PlantT>(params); }
    SampleLoop sample_loop() const override { return &SampleLoopFor<PlantT>; }
    double stroke() const override { return params.stroke; }
    double initial_position() const override { return params.initial_position; }
    double integration_step() const override { return params.integration_step; }
    void set_stroke(double stroke) override { params.stroke = stroke; }
    void set_initial_position(double position) override { params.initial_position = position; }
    typename PlantT::Params params;
  };
  PlantConfig(std::string model, std::unique_ptr<Holder> holder)
      : model_(std::move(model)), holder_(std::move(holder)) {}
  template <typename PlantT>
  TypedHolder<PlantT>* Typed() const;

  std::string model_;
  std::unique_ptr<Holder> holder_;  // never null
};

struct PlantEntry {
  std::string name;
  std::string description;  // one line
  // Reads the plant's keys from the `plant:` map (every key but `model`), checks them (InputError at the
  // offending key) and returns the config (PlantConfig::Of<ThePlant>(name, params)).
  std::function<PlantConfig(YamlReader* plant)> read;
};

// The table, sorted by name.
const std::vector<PlantEntry>& AvailablePlants();
// "electro_hydraulic, simple" (and the extra names, merged in order) for messages.
std::string PlantNamesList(const std::vector<PlantEntry>* extra_plants = nullptr);
// Reads the `plant:` map: `model` (default electro_hydraulic; an unknown name is an InputError listing
// the valid ones), then the keys of that plant. `extra_plants` are searched before the table.
PlantConfig ReadPlantConfig(YamlReader* reader, const std::vector<PlantEntry>* extra_plants = nullptr);
// The plant `model` with its default parameters. Throws InputError for an unknown name.
PlantConfig DefaultPlantConfig(const std::string& model,
                               const std::vector<PlantEntry>* extra_plants = nullptr);
// config.Make().
std::unique_ptr<Plant> MakePlant(const PlantConfig& config);

template <typename PlantT>
PlantConfig PlantConfig::Of(std::string model, const typename PlantT::Params& params) {
  return PlantConfig(std::move(model), std::make_unique<TypedHolder<PlantT>>(params));
}

template <typename PlantT>
PlantConfig::TypedHolder<PlantT>* PlantConfig::Typed() const {
  auto* typed = dynamic_cast<TypedHolder<PlantT>*>(holder_.get());
  if (typed == nullptr)
    throw std::logic_error("PlantConfig: the plant '" + model_ + "' has other parameters");
  return typed;
}

template <typename PlantT>
const typename PlantT::Params& PlantConfig::params() const {
  return Typed<PlantT>()->params;
}

template <typename PlantT>
typename PlantT::Params& PlantConfig::mutable_params() {
  return Typed<PlantT>()->params;
}

}  // namespace nf

#endif  // NF_CONTROL_PLANT_REGISTRY_H_
