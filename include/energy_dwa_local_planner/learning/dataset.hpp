// Dataset: the columns of a learning dataset, one value per sample (DESIGN.md §6), float32 as
// stored on disk, plus the episode id of each sample (train/validation/test split by episode).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace edwa {

struct DatasetColumn {
  std::string name;  // feature name (feature_catalog.hpp) or "<feature>_true", "t"
  std::string unit;
  std::string description;
  std::vector<float> values;
};

struct Dataset {
  std::vector<std::int32_t> episode;
  std::vector<DatasetColumn> columns;

  std::size_t size() const { return episode.size(); }
  // nullptr when there is no such column.
  const DatasetColumn* find(const std::string& name) const;
  const DatasetColumn& column(const std::string& name) const;  // throws InvalidInput when absent
};

}  // namespace edwa
