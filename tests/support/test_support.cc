#include "test_support.h"

#include "archimedes/core/error.h"

#include <H5Cpp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <random>
#include <stdexcept>

namespace archimedes::testing {

namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("archimedes-test-" + std::to_string(getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

namespace {
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}
}  // namespace

CommandResult RunCli(const std::vector<std::string>& args) {
  std::string command = Quote(ARCHIMEDES_CLI);
  for (const std::string& a : args) command += " " + Quote(a);
  command += " 2>&1 </dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  CommandResult result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

fs::path SourceDir() { return fs::path(ARCHIMEDES_SOURCE_DIR); }

fs::path SharedDatasets() {
  const fs::path dir = fs::path(ARCHIMEDES_SOURCE_DIR) / ".." / "shared" / "datasets";
  return fs::is_directory(dir) ? dir.lexically_normal() : fs::path();
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> ReadStrings(const fs::path& file, const std::string& name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::DataSet set = h5.openDataSet(name);
  hsize_t n = 0;
  set.getSpace().getSimpleExtentDims(&n);
  std::vector<char*> raw(n);
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  if (n) set.read(raw.data(), type);
  std::vector<std::string> out;
  for (char* s : raw) {
    out.emplace_back(s ? s : "");
    free(s);
  }
  return out;
}

std::vector<double> ReadDoubles(const fs::path& file, const std::string& name,
                                std::vector<unsigned long long>* shape) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::DataSet set = h5.openDataSet(name);
  H5::DataSpace space = set.getSpace();
  std::vector<hsize_t> dims(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(dims.data());
  std::size_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<double> out(count);
  if (count) set.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  if (shape) shape->assign(dims.begin(), dims.end());
  return out;
}

namespace {

// "/group/attr" or "attr" (on the root): the object's path and the attribute's name.
std::pair<std::string, std::string> SplitAttribute(const std::string& name) {
  const std::size_t slash = name.rfind('/');
  if (slash == std::string::npos) return {"/", name};
  return {slash == 0 ? "/" : name.substr(0, slash), name.substr(slash + 1)};
}

H5::Attribute OpenAttribute(H5::H5File& h5, const std::string& name) {
  const auto [object, attribute] = SplitAttribute(name);
  if (h5.nameExists(object) && h5.childObjType(object) == H5O_TYPE_DATASET) {
    return h5.openDataSet(object).openAttribute(attribute);
  }
  return h5.openGroup(object).openAttribute(attribute);
}

}  // namespace

std::string ReadStringAttribute(const fs::path& file, const std::string& name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::Attribute attribute = OpenAttribute(h5, name);
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

double ReadNumberAttribute(const fs::path& file, const std::string& name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::Attribute attribute = OpenAttribute(h5, name);
  double value = 0;
  attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

namespace {

herr_t CollectDataset(hid_t, const char* name, const H5O_info_t* info, void* paths) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(paths)->push_back(std::string("/") + name);
  return 0;
}

}  // namespace

std::vector<std::string> DatasetPaths(const fs::path& file) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  std::vector<std::string> paths;
  H5Ovisit2(h5.getId(), H5_INDEX_NAME, H5_ITER_INC, CollectDataset, &paths, H5O_INFO_BASIC);
  return paths;
}

bool HasAttribute(const fs::path& file, const std::string& path, const std::string& name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  return H5Aexists_by_name(h5.getId(), path.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string ReadScalarString(const fs::path& file, const std::string& name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::DataSet set = h5.openDataSet(name);
  std::string value;
  set.read(value, set.getStrType());
  return value;
}

std::string InputErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace archimedes::testing
