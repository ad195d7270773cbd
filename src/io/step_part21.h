// A minimal reader of STEP's exchange structure (ISO 10303-21) for the entities OpenCASCADE's
// reader does not translate (AP242 tessellated geometry). Private to io.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace archimedes::io::part21 {

struct Value {
  enum class Kind { kUnset, kNumber, kString, kEnum, kRef, kList, kTyped };
  Kind kind = Kind::kUnset;  // kUnset: '$' or '*'
  double number = 0.0;
  std::int64_t ref = 0;
  std::string text;          // string, enumeration, or the type of a typed parameter
  std::vector<Value> items;  // a list, or the typed parameter's arguments
};

// One partial entity: a simple instance has one, a complex instance one per type.
struct Record {
  std::string type;  // upper case, as written
  std::vector<Value> params;
};

struct Instance {
  std::int64_t id = 0;
  int line = 0;                    // where "#id" is written
  std::vector<std::string> types;  // of its records, in order
  std::size_t begin = 0, end = 0;  // the text after '=' up to the closing ';'
};

class File {
 public:
  // Indexes every instance "#id = ...;" of the text; InputError (naming `name` and the line)
  // for one it cannot delimit or a repeated id.
  File(std::string text, std::string name);

  const std::string& name() const { return name_; }
  const Instance* Find(std::int64_t id) const;
  // Instances with a record of `type`, in file order.
  std::vector<const Instance*> OfType(std::string_view type) const;
  // The instance's records, parsed; InputError at its line if they are malformed.
  std::vector<Record> Records(const Instance& instance) const;

  // InputError at the instance's line: "#id (TYPE): what".
  [[noreturn]] void Fail(const Instance& instance, const std::string& what) const;

 private:
  std::string text_;
  std::string name_;
  std::vector<Instance> instances_;
  std::unordered_map<std::int64_t, std::size_t> by_id_;
};

// The record of `type` among `records`, or nullptr.
const Record* FindRecord(std::span<const Record> records, std::string_view type);

}  // namespace archimedes::io::part21
