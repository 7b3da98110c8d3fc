// A flight code in name only, for test_plugin: the geometric controller (examples/plugins/
// geometric_scalar.h) on the built-in estimate, declared as reading the raw sensors
// (DescribeFlightCode, input MAMBOSIM_INPUT_SENSORS). It records every reading it is given, so
// that the test can compare them with what the built-in estimator consumed, and flies exactly what
// the geometric controller on the estimate flies. The record is process-wide (a test probe, read
// through mambosim_test_sensor_record with --jobs 1): a real plugin keeps no global state.
#include <cstddef>
#include <stdexcept>
#include <memory>
#include <mutex>
#include <vector>

#include <mambosim/plugin_cpp.h>

#include "../../examples/plugins/geometric_scalar.h"

namespace {

std::mutex record_mutex;
std::vector<mambosim::SensorReadings> record;
mambosim::SensorSuiteInfo suite;

class Probe final : public mambosim::Controller {
 public:
  explicit Probe(const mambosim::plugin::Args& a)
      : inner_(a.param("position_omega"), a.param("position_zeta"), a.param("attitude_omega"),
               a.param("attitude_zeta"), a.model, a.param("altitude_ki"), a.control_period) {
    if (!a.sensors) throw std::invalid_argument("the probe reads the sensors and was given no suite");
    const std::lock_guard<std::mutex> lock(record_mutex);
    suite = *a.sensors;
  }
  bool reads_sensors() const override { return true; }
  void ReadSensors(const mambosim::SensorReadings& r) override {
    const std::lock_guard<std::mutex> lock(record_mutex);
    record.push_back(r);
  }
  mambosim::Wrench Step(double t, const mambosim::State& x, const mambosim::FlatOutput& ref) override {
    return inner_.Step(t, x, ref);
  }
  void Allocated(const mambosim::Allocation& a) override { inner_.Allocated(a); }
  const mambosim::VehicleParams& model() const override { return inner_.model(); }
  void Reset() override { inner_.Reset(); }
  std::string Name() const override { return "sensor_probe"; }

 private:
  example::GeometricScalar inner_;
};

std::unique_ptr<mambosim::Controller> MakeProbe(const mambosim::plugin::Args& a) { return std::make_unique<Probe>(a); }

}  // namespace

MAMBOSIM_PLUGIN_CONTROLLERS(mambosim::plugin::DescribeFlightCode<MakeProbe>("sensor_probe", example::kGeometricParams))

// The readings recorded since the last call with clear = 1 (and the suite last given to create()).
extern "C" MAMBOSIM_PLUGIN_EXPORT const mambosim::SensorReadings* mambosim_test_sensor_record(
    std::size_t* n, const mambosim::SensorSuiteInfo** given, int clear) {
  const std::lock_guard<std::mutex> lock(record_mutex);
  if (clear) record.clear();
  *n = record.size();
  *given = &suite;
  return record.data();
}
