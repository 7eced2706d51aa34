// Dataset files: <prefix>.bin holds the columns back to back (little-endian float32, the episode
// id as int32), <prefix>.json the sidecar: format `edwa_dataset` version 1, sample and episode
// counts, the SHA-256 of the .bin, each column's name, unit, dtype, byte offset and meaning, and
// whatever the generator adds (source, seed, noise definition, filter, loads, profiles, speed).
// numpy reads a column as np.fromfile(bin, dtype, count=samples, offset=offset_bytes).
#pragma once

#include <functional>
#include <string>

#include "energy_dwa_local_planner/learning/dataset.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"

namespace edwa {

struct DatasetFiles {
  std::string bin_path;
  std::string json_path;
  std::string sha256;  // hex digest of the .bin
  std::size_t bytes = 0;
};

// Writes both files (creating nothing else); `extra` writes more sidecar fields with the writer
// positioned inside the top-level object. InvalidInput when a file cannot be written.
DatasetFiles writeDataset(const std::string& prefix, const Dataset& dataset,
                          const std::function<void(JsonWriter&)>& extra = {});

// Reads a dataset back from its sidecar; checks sizes and the hash (InvalidInput otherwise).
Dataset readDataset(const std::string& json_path);

}  // namespace edwa
