// docs/sweeps.md's "Every key of sweep, tune and baseline files" is generated from the readers'
// visit functions (StudyFileReference): the committed file must match it, and the generator must
// cover every key the readers accept.
#include <string>

#include <gtest/gtest.h>

#include <mambosim/tune/tune.h>

#include "generated_docs.h"

namespace mambosim {
namespace {

TEST(StudyFileDocs, TheReferenceCoversEveryFileAndKey) {
  const std::string doc = StudyFileReference();
  for (const char* file : {"### Sweep files\n", "### Tune files\n", "### Baseline files\n"})
    EXPECT_NE(doc.find(file), std::string::npos) << file;
  // Rows in full: a required file, the open keys of a grid and its zip, a distribution's bounds
  // per item, a tune optimiser's bounds and default, a baseline metric's tolerance.
  EXPECT_NE(doc.find("| `scenario` | file | required | an existing file, relative to this one |  | the base scenario, "
                     "relative to this file |"),
            std::string::npos);
  EXPECT_NE(doc.find("| `grid.KEY` | list of values | required |"), std::string::npos);
  EXPECT_NE(doc.find("| `grid.zip` | section | optional |"), std::string::npos);
  EXPECT_NE(doc.find("| `grid.zip.KEY` | list of values | required |"), std::string::npos);
  EXPECT_NE(doc.find("| `random.parameters.KEY.normal` | 2 numbers |  | any; ≥ 0 |"), std::string::npos);
  EXPECT_NE(doc.find("| `random.parameters.KEY.scale.uniform` | 2 numbers |"), std::string::npos);
  EXPECT_NE(doc.find("| `optimizer.initial_step` | number | `0.1` | (0, 0.5] |"), std::string::npos);
  EXPECT_NE(doc.find("| `held_out.samples` | integer |  | [1, 100000] |"), std::string::npos);
  EXPECT_NE(doc.find("| `metrics.METRIC.abs_tol` | number or ~ | `~` | ≥ 0 | metric's unit |"), std::string::npos);
}

TEST(StudyFileDocs, TheCommittedFileMatchesTheDeclarations) {
  testing::ExpectGeneratedPart(std::string(MAMBOSIM_SOURCE_DIR) + "/docs/sweeps.md", "<!-- Generated from the visit functions",
                               StudyFileReference(), "test_study_file_docs");
}

}  // namespace
}  // namespace mambosim
