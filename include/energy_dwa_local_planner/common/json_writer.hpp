// JsonWriter: writes indented JSON text (dataset sidecars, tool reports). Strings are escaped;
// non-finite numbers, which JSON cannot hold, are written as null.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace edwa {

class JsonWriter {
 public:
  JsonWriter() = default;
  // A writer of a fragment to be inserted with raw() into a writer `depth` containers deep (its
  // lines indented as they would be there), e.g. a record rendered in a child process.
  explicit JsonWriter(std::size_t depth) : depth_(depth) {}
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& name);
  JsonWriter& value(const std::string& text);
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& value(double number);
  JsonWriter& value(std::int64_t number);
  JsonWriter& value(int number) { return value(static_cast<std::int64_t>(number)); }
  JsonWriter& value(std::uint64_t number) { return value(static_cast<std::int64_t>(number)); }
  JsonWriter& value(bool flag);
  // A value rendered by JsonWriter(depth) with depth = the containers open here: inserted as it is.
  JsonWriter& raw(const std::string& rendered);
  // key(name).value(v) in one call.
  template <class T>
  JsonWriter& field(const std::string& name, const T& v) { return key(name).value(v); }
  const std::string& text() const { return out_; }

 private:
  void beforeValue();
  void newline();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
  std::size_t depth_ = 0;  // containers open around this writer's text (a fragment's)
};

std::string jsonEscape(const std::string& text);

}  // namespace edwa
