// Locates the optional reference data (../shared/data relative to the repository root, or
// $AXIS_SHARED_DATA). Tests that use it skip cleanly when it is absent.
#pragma once

#include <string>

namespace axis::test {

// The data directory with a trailing '/', or "" when it cannot be found.
std::string shared_data_dir();
// True when that directory is absent, after printing "SKIPPED: <what> ..." once per call site.
// For doctest's skip decorator, so a missing directory shows in the run's skipped count:
//   TEST_CASE("..." * doctest::skip(axis::test::shared_data_absent("what the test checks")))
bool shared_data_absent(const char* what);
// Whole file contents, or false.
bool read_text_file(const std::string& path, std::string& out);

} // namespace axis::test
