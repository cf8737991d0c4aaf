// Locates the optional reference data (../shared/data relative to the repository root, or
// $AXIS_SHARED_DATA). Tests that use it skip cleanly when it is absent.
#pragma once

#include <string>

namespace axis::test {

// The data directory with a trailing '/', or "" when it cannot be found.
std::string shared_data_dir();
// Whole file contents, or false.
bool read_text_file(const std::string& path, std::string& out);

} // namespace axis::test
