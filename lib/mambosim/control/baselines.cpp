#include <mambosim/control/baselines.h>

#include <mambosim/control/indi.h>
#include <mambosim/control/mellinger.h>
#include <mambosim/control/se3.h>

namespace mambosim {

namespace {

std::vector<ControllerParameter> GainParameters() {
  const TrackingGains d;
  return {{"position_frequency_xy", d.position_frequency_xy, 0.01, 1000.0},
          {"position_frequency_z", d.position_frequency_z, 0.01, 1000.0},
          {"position_damping", d.position_damping, 0.01, 10.0},
          {"attitude_frequency_rp", d.attitude_frequency_rp, 0.01, 1000.0},
          {"attitude_frequency_yaw", d.attitude_frequency_yaw, 0.01, 1000.0},
          {"attitude_damping", d.attitude_damping, 0.01, 10.0}};
}

TrackingGains GainsFrom(const ControllerParameters& p) {
  TrackingGains g;
  g.position_frequency_xy = p.at("position_frequency_xy");
  g.position_frequency_z = p.at("position_frequency_z");
  g.position_damping = p.at("position_damping");
  g.attitude_frequency_rp = p.at("attitude_frequency_rp");
  g.attitude_frequency_yaw = p.at("attitude_frequency_yaw");
  g.attitude_damping = p.at("attitude_damping");
  return g;
}

}  // namespace

std::vector<ControllerFactory> BaselineControllerFactories() {
  std::vector<ControllerFactory> out;
  ControllerFactory se3;
  se3.type = "se3";
  se3.parameters = GainParameters();
  se3.make = [](const ControllerParameters& p, const VehicleParams& model) -> std::unique_ptr<Controller> {
    return std::make_unique<Se3Controller>(Se3Params{GainsFrom(p)}, model);
  };
  out.push_back(std::move(se3));

  ControllerFactory mk;
  mk.type = "mellinger";
  mk.parameters = GainParameters();
  mk.make = [](const ControllerParameters& p, const VehicleParams& model) -> std::unique_ptr<Controller> {
    return std::make_unique<MellingerController>(MellingerParams{GainsFrom(p)}, model);
  };
  out.push_back(std::move(mk));

  ControllerFactory indi;
  indi.type = "indi";
  indi.parameters = GainParameters();
  const IndiParams d;
  indi.parameters.push_back({"filter_frequency", d.filter_frequency, 0.1, 10000.0});
  indi.parameters.push_back({"filter_damping", d.filter_damping, 0.01, 10.0});
  indi.make = [](const ControllerParameters& p, const VehicleParams& model) -> std::unique_ptr<Controller> {
    IndiParams ip;
    ip.gains = GainsFrom(p);
    ip.filter_frequency = p.at("filter_frequency");
    ip.filter_damping = p.at("filter_damping");
    return std::make_unique<IndiController>(ip, model);
  };
  out.push_back(std::move(indi));
  return out;
}

}  // namespace mambosim
