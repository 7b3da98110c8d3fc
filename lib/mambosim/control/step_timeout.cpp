#include <mambosim/control/step_timeout.h>

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

namespace mambosim {
namespace {

class TimedController final : public Controller {
 public:
  TimedController(std::unique_ptr<Controller> inner, double seconds) : inner_(std::move(inner)), seconds_(seconds) {}

  Wrench Step(double t, const State& x, const FlatOutput& ref) override {
    return Timed(t, [&] { return inner_->Step(t, x, ref); });
  }
  Wrench StepWithFlatState(double t, const State& x, const FlatReference& ref) override {
    return Timed(t, [&] { return inner_->StepWithFlatState(t, x, ref); });
  }
  CommandLevel level() const override { return inner_->level(); }
  Command StepCommand(double t, const State& x, const FlatReference& ref) override {
    return Timed(t, [&] { return inner_->StepCommand(t, x, ref); });
  }
  void Allocated(const Allocation& allocation) override { inner_->Allocated(allocation); }
  bool reads_sensors() const override { return inner_->reads_sensors(); }
  void ReadSensors(const SensorReadings& readings) override { inner_->ReadSensors(readings); }
  const VehicleParams& model() const override { return inner_->model(); }
  void Reset() override { inner_->Reset(); }
  std::string Name() const override { return inner_->Name(); }

 private:
  template <class F>
  auto Timed(double t, F&& step) -> decltype(step()) {
    const auto start = std::chrono::steady_clock::now();
    auto out = step();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (took > seconds_)
      throw std::runtime_error(fmt::format("controller '{}': the step at t = {:.4f} s took {:.3g} s of wall time, "
                                           "over the timeout of {:g} s (controller.timeout)",
                                           inner_->Name(), t, took, seconds_));
    return out;
  }

  std::unique_ptr<Controller> inner_;
  double seconds_;
};

}  // namespace

std::unique_ptr<Controller> WithStepTimeout(std::unique_ptr<Controller> controller, double seconds) {
  if (!controller) return controller;
  return std::make_unique<TimedController>(std::move(controller), seconds);
}

}  // namespace mambosim
