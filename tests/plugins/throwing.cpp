// A C++ plugin whose controller throws from Step after 0.5 s (for test_plugin): the C++ layer
// must turn the exception into the step's error, and the run must end controller_failed with
// its what(), the process intact.
#include <memory>
#include <stdexcept>
#include <string>

#include <mambosim/plugin_cpp.h>

namespace {

class Throwing final : public mambosim::Controller {
 public:
  explicit Throwing(const mambosim::VehicleParams& model) : model_(model) {}
  mambosim::Wrench Step(double t, const mambosim::State&, const mambosim::FlatOutput&) override {
    if (t >= 0.5) throw std::runtime_error("matrix not positive definite in the observer update");
    mambosim::Wrench w;
    w.thrust = model_.mass * model_.gravity;
    return w;
  }
  const mambosim::VehicleParams& model() const override { return model_; }
  void Reset() override {}
  std::string Name() const override { return "throwing"; }

 private:
  mambosim::VehicleParams model_;
};

std::unique_ptr<mambosim::Controller> MakeThrowing(const mambosim::plugin::Args& a) {
  return std::make_unique<Throwing>(a.model);
}

}  // namespace

MAMBOSIM_PLUGIN_CONTROLLERS(mambosim::plugin::Describe<MakeThrowing>("throwing"))
