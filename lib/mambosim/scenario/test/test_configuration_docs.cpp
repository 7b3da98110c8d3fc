// docs/configuration.md's "Every key" is generated from the schema (ConfigurationReference): the
// committed file must match it, and the generator must cover every key a file may hold.
#include <string>

#include <gtest/gtest.h>

#include <mambosim/control/registry.h>
#include <mambosim/scenario/config.h>

#include "generated_docs.h"

namespace mambosim {
namespace {

TEST(ConfigurationDocs, TheReferenceCoversEverySectionAndRegisteredType) {
  const std::string doc = ConfigurationReference();
  for (const char* section : {"vehicle", "controller", "reference", "initial_state", "integrator", "termination", "sensor",
                              "estimator", "disturbance", "plant_mismatch", "actuator", "wind", "ground", "takeoff",
                              "aerodynamics", "metrics", "output"})
    EXPECT_NE(doc.find(std::string("### `") + section + "`\n"), std::string::npos) << section;
  for (const std::string& type : RegisteredControllerTypes())
    EXPECT_NE(doc.find("#### `type: " + type + "`\n"), std::string::npos) << type;
  for (const char* type : {"hover", "step", "lemniscate", "circle", "waypoints"})
    EXPECT_NE(doc.find(std::string("#### `type: ") + type + "`\n"), std::string::npos) << type;
  // A few rows in full: a required vehicle number, a default with its bounds, a nested key, an
  // optional section, a registered controller's gain with the unit it declares.
  EXPECT_NE(doc.find("| `mass` | number | required | &gt; 0 | kg | mass m |"), std::string::npos);
  EXPECT_NE(doc.find("| `rtol` | number | `1e-06` | [1e-14, 0.1] |"), std::string::npos);
  EXPECT_NE(doc.find("| `gust.length` | number | required | &gt; 0 | m |"), std::string::npos);
  EXPECT_NE(doc.find("| `gyro.vibration` | section | optional |"), std::string::npos);
  EXPECT_NE(doc.find("| `params.filter_frequency` | number | `20` | [0.1, 10000] | rad/s |"), std::string::npos);
  EXPECT_NE(doc.find("| `gains.xy.p` | number | required | any | rad/m |"), std::string::npos);
}

TEST(ConfigurationDocs, TheCommittedFileMatchesTheSchema) {
  testing::ExpectGeneratedPart(std::string(MAMBOSIM_SOURCE_DIR) + "/docs/configuration.md", "<!-- Generated from the schema",
                               ConfigurationReference(), "test_configuration_docs");
}

}  // namespace
}  // namespace mambosim
