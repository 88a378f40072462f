#pragma once
// The `# key = value [unit]` lines that head every output file.

#include <string>
#include <vector>

namespace syncseg::tools {

struct MetadataEntry {
  std::string key;
  std::string value;
  std::string unit;  ///< "" when the value has none
};

using Metadata = std::vector<MetadataEntry>;

}  // namespace syncseg::tools
