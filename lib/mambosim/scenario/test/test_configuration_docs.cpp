// docs/configuration.md's "Every key" is generated from the schema (ConfigurationReference): the
// committed file must match it, and the generator must cover every key a file may hold.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <mambosim/control/registry.h>
#include <mambosim/scenario/config.h>

namespace mambosim {
namespace {

const std::string kDocs = std::string(MAMBOSIM_SOURCE_DIR) + "/docs/configuration.md";
constexpr const char* kBegin = "<!-- Generated from the schema";
constexpr const char* kEnd = "<!-- End of the generated part. -->\n";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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
  // docs/configuration.md's generated part; MAMBOSIM_WRITE_DOCS=1 rewrites it.
  const std::string generated = ConfigurationReference() + kEnd;
  std::string written = Read(kDocs);
  const std::size_t begin = written.find(kBegin), end = written.find(kEnd);
  if (std::getenv("MAMBOSIM_WRITE_DOCS")) {
    written = begin == std::string::npos || end == std::string::npos
                  ? written + "\n" + generated
                  : written.substr(0, begin) + generated + written.substr(end + std::string(kEnd).size());
    std::ofstream(kDocs, std::ios::binary) << written;
  }
  written = Read(kDocs);
  const std::size_t b = written.find(kBegin), e = written.find(kEnd);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos)
      << kDocs << " has no generated part: run MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_configuration_docs";
  EXPECT_TRUE(written.substr(b, e + std::string(kEnd).size() - b) == generated)
      << "docs/configuration.md differs from the schema: rerun "
         "MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_configuration_docs";
}

}  // namespace
}  // namespace mambosim
