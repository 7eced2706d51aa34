#include "energy_dwa_local_planner/learning/dataset_file.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <set>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/sha256.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"

namespace edwa {
namespace {

bool littleEndian() {
  const std::uint16_t probe = 1;
  std::uint8_t first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

DatasetFiles writeDataset(const std::string& prefix, const Dataset& d, const std::function<void(JsonWriter&)>& extra) {
  if (!littleEndian()) throw InvalidInput("host byte order", "big-endian", "a little-endian machine (the file format)");
  for (const DatasetColumn& c : d.columns)
    if (c.values.size() != d.size())
      throw InvalidInput("dataset column " + c.name, std::to_string(c.values.size()) + " values",
                         std::to_string(d.size()) + " (one per sample)");
  DatasetFiles files{prefix + ".bin", prefix + ".json", "", 0};
  std::ofstream bin(files.bin_path, std::ios::binary | std::ios::trunc);
  if (!bin) throw InvalidInput("dataset file", "'" + files.bin_path + "'", "a writable path");
  Sha256 hash;
  const auto write = [&](const void* data, std::size_t bytes) {
    bin.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    hash.update(data, bytes);
    files.bytes += bytes;
  };
  JsonWriter json;
  json.beginObject();
  json.field("format", "edwa_dataset").field("version", 1);
  json.field("data_file", baseName(files.bin_path));
  json.field("byte_order", "little");
  json.field("samples", static_cast<std::uint64_t>(d.size()));
  const std::set<std::int32_t> episodes(d.episode.begin(), d.episode.end());
  json.field("episodes", static_cast<std::uint64_t>(episodes.size()));
  json.key("columns").beginArray();
  for (const DatasetColumn& c : d.columns) {
    json.beginObject().field("name", c.name).field("unit", c.unit).field("dtype", "float32");
    json.field("offset_bytes", static_cast<std::uint64_t>(files.bytes)).field("description", c.description).endObject();
    write(c.values.data(), c.values.size() * sizeof(float));
  }
  json.beginObject().field("name", "episode").field("unit", "").field("dtype", "int32");
  json.field("offset_bytes", static_cast<std::uint64_t>(files.bytes));
  json.field("description", "episode id (split train/validation/test by this)").endObject();
  write(d.episode.data(), d.episode.size() * sizeof(std::int32_t));
  json.endArray();
  bin.close();
  if (!bin) throw InvalidInput("dataset file", "'" + files.bin_path + "'", "a completed write (disk full?)");
  files.sha256 = hash.hexDigest();
  json.field("sha256", files.sha256);
  json.field("bytes", static_cast<std::uint64_t>(files.bytes));
  if (extra) extra(json);
  json.endObject();
  std::ofstream side(files.json_path, std::ios::trunc);
  if (!side) throw InvalidInput("dataset sidecar", "'" + files.json_path + "'", "a writable path");
  side << json.text();
  if (!side) throw InvalidInput("dataset sidecar", "'" + files.json_path + "'", "a completed write");
  return files;
}

Dataset readDataset(const std::string& json_path) {
  const YamlReader root = YamlReader::fromFile(json_path);
  if (root.text("format") != "edwa_dataset")
    throw InvalidInput(root.where("format"), "'" + root.text("format") + "'", "'edwa_dataset'");
  const std::size_t n = static_cast<std::size_t>(root.number("samples"));
  const std::string bin_path = directoryOf(json_path) + "/" + root.text("data_file");
  std::ifstream bin(bin_path, std::ios::binary);
  if (!bin) throw InvalidInput(root.where("data_file"), "'" + bin_path + "'", "a readable file");
  const std::string bytes((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
  const std::string digest = sha256Hex(bytes.data(), bytes.size());
  if (digest != root.text("sha256"))
    throw InvalidInput(root.where("sha256"), root.text("sha256"), "the SHA-256 of " + bin_path + " (" + digest + ")");
  Dataset d;
  for (const YamlReader& c : root.sequence("columns")) {
    const std::string dtype = c.text("dtype");
    const std::size_t offset = static_cast<std::size_t>(c.number("offset_bytes"));
    const std::size_t width = 4;
    if (offset + n * width > bytes.size())
      throw InvalidInput(c.where("offset_bytes"), std::to_string(offset), "a column inside the " +
                                                                             std::to_string(bytes.size()) + "-byte file");
    if (dtype == "int32" && c.text("name") == "episode") {
      d.episode.resize(n);
      std::memcpy(d.episode.data(), bytes.data() + offset, n * width);
    } else if (dtype == "float32") {
      DatasetColumn col{c.text("name"), c.text("unit"), c.text("description", ""), std::vector<float>(n)};
      std::memcpy(col.values.data(), bytes.data() + offset, n * width);
      d.columns.push_back(std::move(col));
    } else {
      throw InvalidInput(c.where("dtype"), "'" + dtype + "'", "float32 (or int32 for episode)");
    }
  }
  if (d.episode.size() != n) throw InvalidInput(root.where("columns"), "no episode column", "an int32 episode column");
  return d;
}

}  // namespace edwa
