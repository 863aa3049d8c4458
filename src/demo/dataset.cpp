#include "egads/demo/dataset.h"

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

#include "egads/common/error.h"

namespace egads::demo {

namespace {

// The env.* keys of the frame, one place: ObsOptionsJson writes them and
// CompareFrame checks them.
struct FrameKey {
  const char* key;
  nlohmann::json (*get)(const ObservationOptions&);
};
const FrameKey kFrameKeys[] = {
    {"obs_range_m", [](const ObservationOptions& o) { return nlohmann::json(o.range_m); }},
    {"d_behind_m", [](const ObservationOptions& o) { return nlohmann::json(o.d_behind_m); }},
    {"history", [](const ObservationOptions& o) { return nlohmann::json(o.history); }},
    {"speed_gauge_mps", [](const ObservationOptions& o) { return nlohmann::json(o.speed_gauge_mps); }},
    {"steer_gauge_rad", [](const ObservationOptions& o) { return nlohmann::json(o.steer_gauge_rad); }},
    {"route_gauge_m", [](const ObservationOptions& o) { return nlohmann::json(o.route_gauge_m); }},
    {"out_of_lane_gauge_m", [](const ObservationOptions& o) { return nlohmann::json(o.out_of_lane_gauge_m); }},
    {"route_width_m", [](const ObservationOptions& o) { return nlohmann::json(o.route_width_m); }},
    {"traffic_lights", [](const ObservationOptions& o) { return nlohmann::json(o.traffic_lights); }},
};

}  // namespace

nlohmann::json ObsOptionsJson(const ObservationOptions& o) {
  nlohmann::json j = {{"types", o.types}, {"image_size", o.image_size_px}};
  for (const FrameKey& k : kFrameKeys) j[k.key] = k.get(o);
  j["lidar_rays"] = o.lidar_rays;
  j["lidar_range_m"] = o.lidar_range_m;
  return j;
}

std::optional<FrameMismatch> CompareFrame(const nlohmann::json& stored, const ObservationOptions& run) {
  const ObservationOptions defaults;
  for (const FrameKey& k : kFrameKeys) {
    const double want = k.get(run).get<double>();
    const nlohmann::json fallback = k.get(defaults);
    const nlohmann::json value = stored.is_object() ? stored.value(k.key, fallback) : fallback;
    const double has = value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
    if (!(has == want)) return FrameMismatch{k.key, want, has};
  }
  return std::nullopt;
}

namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "DatasetWriter keeps its hid_t as std::int64_t");

constexpr unsigned kDeflateLevel = 3;
constexpr const char* kReservedRootAttributes[] = {"total_episodes", "total_steps",
                                                   "format_version"};

std::string EpisodeName(int index) { return "episode_" + std::to_string(index); }

// Errors become IoError (see Site); HDF5 must not also print its own stack.
void SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The most specific message on HDF5's error stack ("" when empty); clears it.
std::string TakeHdf5Message() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
        if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message;
}

// An HDF5 identifier, closed with its H5?close function on scope exit.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Handle& operator=(Handle&&) = delete;
  Handle(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  Closer close_;
};

// The file HDF5 calls work on and what it should be: every failure becomes
// IoError(path, expected, "<object>: <what>[: <HDF5 message>]").
struct Site {
  std::string path;
  std::string expected;

  [[noreturn]] void Fail(const std::string& object, const std::string& what) const {
    throw IoError(path, expected, object.empty() ? what : object + ": " + what);
  }
  [[noreturn]] void FailHdf5(const std::string& object, const std::string& what) const {
    const std::string message = TakeHdf5Message();
    Fail(object, message.empty() ? what : what + ": " + message);
  }
  Handle Open(hid_t id, Handle::Closer close, const std::string& object,
              const std::string& what) const {
    if (id < 0) FailHdf5(object, what);
    return Handle(id, close);
  }
  void Check(herr_t status, const std::string& object, const std::string& what) const {
    if (status < 0) FailHdf5(object, what);
  }
};

// Element types of the datasets: file type, memory type, and how a stored
// type is recognised when reading.
template <class T>
struct Element;
template <>
struct Element<uint8_t> {
  static hid_t File() { return H5T_STD_U8LE; }
  static hid_t Memory() { return H5T_NATIVE_UINT8; }
  static constexpr const char* kName = "uint8";
  static bool Matches(hid_t type) {
    return H5Tget_class(type) == H5T_INTEGER && H5Tget_size(type) == 1 &&
           H5Tget_sign(type) == H5T_SGN_NONE;
  }
};
template <>
struct Element<float> {
  static hid_t File() { return H5T_IEEE_F32LE; }
  static hid_t Memory() { return H5T_NATIVE_FLOAT; }
  static constexpr const char* kName = "float32";
  static bool Matches(hid_t type) { return H5Tget_class(type) == H5T_FLOAT; }
};

std::string Join(const std::string& object, const std::string& name) { return object + "/" + name; }

std::string FormatShape(const std::vector<hsize_t>& dims) {
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < dims.size(); ++i) os << (i ? ", " : "") << dims[i];
  os << (dims.size() == 1 ? ",)" : ")");
  return os.str();
}

// ---------------------------------------------------------------- writing

Handle VariableString(const Site& s, const std::string& object) {
  Handle type = s.Open(H5Tcopy(H5T_C_S1), H5Tclose, object, "cannot create a string type");
  s.Check(H5Tset_size(type.get(), H5T_VARIABLE), object, "cannot create a string type");
  s.Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), object, "cannot create a string type");
  return type;
}

void WriteScalarAttribute(const Site& s, hid_t loc, const std::string& object,
                          const std::string& name, hid_t file_type, hid_t memory_type,
                          const void* value) {
  const std::string what = "cannot write attribute '" + name + "'";
  Handle space = s.Open(H5Screate(H5S_SCALAR), H5Sclose, object, what);
  Handle attr =
      s.Open(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose, object, what);
  s.Check(H5Awrite(attr.get(), memory_type, value), object, what);
}

void WriteAttribute(const Site& s, hid_t loc, const std::string& object, const std::string& name,
                    long long value, hid_t file_type) {
  WriteScalarAttribute(s, loc, object, name, file_type, H5T_NATIVE_LLONG, &value);
}

void WriteAttribute(const Site& s, hid_t loc, const std::string& object, const std::string& name,
                    double value) {
  WriteScalarAttribute(s, loc, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void WriteAttribute(const Site& s, hid_t loc, const std::string& object, const std::string& name,
                    const std::string& value) {
  Handle type = VariableString(s, object);
  const char* text = value.c_str();
  WriteScalarAttribute(s, loc, object, name, type.get(), type.get(), &text);
}

// A string or number of the writer's root_attributes.
void WriteJsonAttribute(const Site& s, hid_t loc, const std::string& name,
                        const nlohmann::json& value) {
  if (value.is_string()) {
    WriteAttribute(s, loc, "/", name, value.get<std::string>());
  } else if (value.is_number_float()) {
    WriteAttribute(s, loc, "/", name, value.get<double>());
  } else if (value.is_number_unsigned() &&
             value.get<unsigned long long>() >
                 static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
    const unsigned long long u = value.get<unsigned long long>();
    WriteScalarAttribute(s, loc, "/", name, H5T_STD_U64LE, H5T_NATIVE_ULLONG, &u);
  } else {
    WriteAttribute(s, loc, "/", name, value.get<long long>(), H5T_STD_I64LE);
  }
}

// Writes `data` (row-major, shape dims) as dataset `name` of loc. Compressed
// datasets get one chunk per index of the first dimension (one frame).
template <class T>
void WriteDataset(const Site& s, hid_t loc, const std::string& object, const std::string& name,
                  const std::vector<hsize_t>& dims, const std::vector<T>& data, bool compress) {
  const std::string where = Join(object, name);
  const int rank = static_cast<int>(dims.size());
  Handle space = s.Open(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, where,
                        "cannot create dataspace");
  Handle dcpl = s.Open(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, where, "cannot create properties");
  if (compress) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;
    s.Check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), where, "cannot set chunking");
    s.Check(H5Pset_deflate(dcpl.get(), kDeflateLevel), where, "cannot set deflate compression");
  }
  Handle dset = s.Open(H5Dcreate2(loc, name.c_str(), Element<T>::File(), space.get(), H5P_DEFAULT,
                                  dcpl.get(), H5P_DEFAULT),
                       H5Dclose, where, "cannot create dataset");
  if (data.empty())
    return;  // a zero-size dataset has nothing to write (and H5Dwrite wants a buffer)
  s.Check(H5Dwrite(dset.get(), Element<T>::Memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          where, "cannot write dataset");
}

Handle CreateGroup(const Site& s, hid_t loc, const std::string& name, const std::string& object) {
  return s.Open(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                object, "cannot create group");
}

void WriteEpisodeAttributes(const Site& s, hid_t group, const std::string& object,
                            const DemoEpisode& e, int id) {
  WriteAttribute(s, group, object, "id", id, H5T_STD_I32LE);
  WriteAttribute(s, group, object, "total_steps", e.steps(), H5T_STD_I32LE);
  WriteAttribute(s, group, object, "net", e.net);
  WriteAttribute(s, group, object, "source", e.source);
  WriteAttribute(s, group, object, "ego_id", e.ego_id);
  WriteAttribute(s, group, object, "fit_rms_position_m", e.fit_rms_position_m);
  WriteAttribute(s, group, object, "fit_rms_heading_rad", e.fit_rms_heading_rad);
  WriteAttribute(s, group, object, "fit_rms_speed_mps", e.fit_rms_speed_mps);
  WriteAttribute(s, group, object, "fit_max_position_m", e.fit_max_position_m);
  WriteAttribute(s, group, object, "obs_options", e.obs_options.dump());
}

void WriteEpisode(const Site& s, hid_t file, const std::string& name, const DemoEpisode& e,
                  int id) {
  const auto n = static_cast<hsize_t>(e.steps());
  Handle group = CreateGroup(s, file, name, name);
  WriteEpisodeAttributes(s, group.get(), name, e, id);

  const std::string obs_object = Join(name, "observations");
  Handle obs = CreateGroup(s, group.get(), "observations", obs_object);
  for (const auto& [type, bytes] : e.observations) {
    const std::vector<hsize_t> dims = {n + 1, static_cast<hsize_t>(e.height),
                                       static_cast<hsize_t>(e.width),
                                       static_cast<hsize_t>(e.channels.at(type))};
    WriteDataset(s, obs.get(), obs_object, type, dims, bytes, /*compress=*/true);
  }
  WriteDataset(s, group.get(), name, "actions", {n, 2}, e.actions, false);
  WriteDataset(s, group.get(), name, "rewards", {n}, e.rewards, false);
  WriteDataset(s, group.get(), name, "terminations", {n}, e.terminations, false);
  WriteDataset(s, group.get(), name, "truncations", {n}, e.truncations, false);

  const std::string infos_object = Join(name, "infos");
  Handle infos = CreateGroup(s, group.get(), "infos", infos_object);
  for (const auto& [info, values] : e.infos)
    WriteDataset(s, infos.get(), infos_object, info, {n}, values, false);
}

void ValidateRootAttributes(const nlohmann::json& attributes) {
  EGADS_CHECK(attributes.is_null() || attributes.is_object(),
              "root_attributes must be a JSON object, got " << attributes.dump());
  if (attributes.is_null()) return;
  for (const auto& [key, value] : attributes.items()) {
    EGADS_CHECK(!key.empty(), "root_attributes has an empty name");
    for (const char* reserved : kReservedRootAttributes) {
      EGADS_CHECK(key != reserved,
                  "root_attributes must not set '" << key << "' (written by the writer)");
    }
    EGADS_CHECK(
        value.is_string() || value.is_number(),
        "root_attributes['" << key << "'] must be a string or number, got " << value.dump());
  }
}

// ---------------------------------------------------------------- reading

Handle OpenForReading(const Site& s) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.path, ec)) s.Fail("", "no such file");
  if (H5Fis_hdf5(s.path.c_str()) <= 0) {
    TakeHdf5Message();
    s.Fail("", "not an HDF5 file");
  }
  return s.Open(H5Fopen(s.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "",
                "cannot open the file");
}

Handle OpenAttribute(const Site& s, hid_t loc, const std::string& object, const std::string& name) {
  if (H5Aexists(loc, name.c_str()) <= 0) s.Fail(object, "missing attribute '" + name + "'");
  return s.Open(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, object,
                "cannot open attribute '" + name + "'");
}

// The attribute's type, after checking that it holds a single value.
Handle ScalarAttributeType(const Site& s, hid_t attr, const std::string& object,
                           const std::string& name) {
  Handle space =
      s.Open(H5Aget_space(attr), H5Sclose, object, "cannot read attribute '" + name + "'");
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    s.Fail(object, "attribute '" + name + "' is not a scalar");
  return s.Open(H5Aget_type(attr), H5Tclose, object, "cannot read attribute '" + name + "'");
}

void ReadScalar(const Site& s, hid_t attr, hid_t memory_type, void* out, const std::string& object,
                const std::string& name) {
  s.Check(H5Aread(attr, memory_type, out), object, "cannot read attribute '" + name + "'");
}

long long ReadIntAttribute(const Site& s, hid_t loc, const std::string& object,
                           const std::string& name) {
  Handle attr = OpenAttribute(s, loc, object, name);
  Handle type = ScalarAttributeType(s, attr.get(), object, name);
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    s.Fail(object, "attribute '" + name + "' is not an integer");
  long long value = 0;
  ReadScalar(s, attr.get(), H5T_NATIVE_LLONG, &value, object, name);
  return value;
}

double ReadDoubleAttribute(const Site& s, hid_t loc, const std::string& object,
                           const std::string& name) {
  Handle attr = OpenAttribute(s, loc, object, name);
  Handle type = ScalarAttributeType(s, attr.get(), object, name);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    s.Fail(object, "attribute '" + name + "' is not a number");
  double value = 0;
  ReadScalar(s, attr.get(), H5T_NATIVE_DOUBLE, &value, object, name);
  return value;
}

// Variable-length or fixed-length (as h5py writes numpy bytes) strings.
std::string ReadString(const Site& s, hid_t attr, hid_t type, const std::string& object,
                       const std::string& name) {
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    ReadScalar(s, attr, type, &text, object, name);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  std::vector<char> buffer(H5Tget_size(type) + 1, '\0');
  ReadScalar(s, attr, type, buffer.data(), object, name);
  return std::string(buffer.data());
}

std::string ReadStringAttribute(const Site& s, hid_t loc, const std::string& object,
                                const std::string& name) {
  Handle attr = OpenAttribute(s, loc, object, name);
  Handle type = ScalarAttributeType(s, attr.get(), object, name);
  if (H5Tget_class(type.get()) != H5T_STRING)
    s.Fail(object, "attribute '" + name + "' is not a string");
  return ReadString(s, attr.get(), type.get(), object, name);
}

// Scalar string and number attributes as JSON; other kinds (arrays, compound
// types a foreign tool may have added) are left out.
nlohmann::json ReadJsonAttribute(const Site& s, hid_t loc, const std::string& name) {
  Handle attr = OpenAttribute(s, loc, "/", name);
  Handle space =
      s.Open(H5Aget_space(attr.get()), H5Sclose, "/", "cannot read attribute '" + name + "'");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return nullptr;
  Handle type =
      s.Open(H5Aget_type(attr.get()), H5Tclose, "/", "cannot read attribute '" + name + "'");
  switch (H5Tget_class(type.get())) {
    case H5T_STRING:
      return ReadString(s, attr.get(), type.get(), "/", name);
    case H5T_FLOAT: {
      double value = 0;
      ReadScalar(s, attr.get(), H5T_NATIVE_DOUBLE, &value, "/", name);
      return value;
    }
    case H5T_INTEGER:
      if (H5Tget_sign(type.get()) == H5T_SGN_NONE) {
        unsigned long long value = 0;
        ReadScalar(s, attr.get(), H5T_NATIVE_ULLONG, &value, "/", name);
        return value;
      } else {
        long long value = 0;
        ReadScalar(s, attr.get(), H5T_NATIVE_LLONG, &value, "/", name);
        return value;
      }
    default:
      return nullptr;
  }
}

std::vector<std::string> AttributeNames(const Site& s, hid_t loc, const std::string& object) {
  std::vector<std::string> names;
  const herr_t status = H5Aiterate2(
      loc, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  s.Check(status, object, "cannot list attributes");
  return names;
}

std::vector<std::string> LinkNames(const Site& s, hid_t group, const std::string& object) {
  H5G_info_t info;
  s.Check(H5Gget_info(group, &info), object, "cannot list group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) s.FailHdf5(object, "cannot list group");
    std::vector<char> name(static_cast<size_t>(size) + 1, '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                           H5P_DEFAULT) < 0) {
      s.FailHdf5(object, "cannot list group");
    }
    names.emplace_back(name.data());
  }
  return names;
}

Handle OpenGroup(const Site& s, hid_t loc, const std::string& name, const std::string& object) {
  if (H5Lexists(loc, name.c_str(), H5P_DEFAULT) <= 0) s.Fail(object, "no such group");
  return s.Open(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose, object, "cannot open group");
}

// Dataset `name` of loc as T (its stored type must be T's kind); *dims
// receives its shape.
template <class T>
std::vector<T> ReadDataset(const Site& s, hid_t loc, const std::string& object,
                           const std::string& name, std::vector<hsize_t>* dims) {
  const std::string where = Join(object, name);
  if (H5Lexists(loc, name.c_str(), H5P_DEFAULT) <= 0) s.Fail(where, "no such dataset");
  Handle dset =
      s.Open(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, where, "cannot open dataset");
  Handle type = s.Open(H5Dget_type(dset.get()), H5Tclose, where, "cannot read dataset type");
  if (!Element<T>::Matches(type.get()))
    s.Fail(where, std::string("wrong element type, expected ") + Element<T>::kName);
  Handle space = s.Open(H5Dget_space(dset.get()), H5Sclose, where, "cannot read dataset shape");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) s.FailHdf5(where, "cannot read dataset shape");
  dims->assign(static_cast<size_t>(rank), 0);
  s.Check(H5Sget_simple_extent_dims(space.get(), dims->data(), nullptr), where,
          "cannot read dataset shape");
  std::vector<T> data(static_cast<size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (data.empty()) return data;
  s.Check(H5Dread(dset.get(), Element<T>::Memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          where, "cannot read dataset");
  return data;
}

void RequireShape(const Site& s, const std::string& where, const std::vector<hsize_t>& dims,
                  const std::vector<hsize_t>& expected) {
  if (dims != expected)
    s.Fail(where, "shape " + FormatShape(dims) + ", expected " + FormatShape(expected));
}

std::string RequireFormat(const Site& s, hid_t file) {
  if (H5Aexists(file, "format_version") <= 0) s.Fail("/", "no attribute 'format_version'");
  std::string version = ReadStringAttribute(s, file, "/", "format_version");
  if (version != kFormatVersion) s.Fail("/", "format_version is '" + version + "'");
  return version;
}

void ReadEpisodeAttributes(const Site& s, hid_t group, const std::string& object, DemoEpisode* e) {
  e->net = ReadStringAttribute(s, group, object, "net");
  e->source = ReadStringAttribute(s, group, object, "source");
  e->ego_id = ReadStringAttribute(s, group, object, "ego_id");
  e->fit_rms_position_m = ReadDoubleAttribute(s, group, object, "fit_rms_position_m");
  e->fit_rms_heading_rad = ReadDoubleAttribute(s, group, object, "fit_rms_heading_rad");
  e->fit_rms_speed_mps = ReadDoubleAttribute(s, group, object, "fit_rms_speed_mps");
  e->fit_max_position_m = ReadDoubleAttribute(s, group, object, "fit_max_position_m");
  const std::string options = ReadStringAttribute(s, group, object, "obs_options");
  try {
    e->obs_options = nlohmann::json::parse(options);
  } catch (const nlohmann::json::exception& ex) {
    s.Fail(object, std::string("attribute 'obs_options' is not JSON: ") + ex.what());
  }
}

void ReadObservations(const Site& s, hid_t episode, const std::string& object, hsize_t n,
                      DemoEpisode* e) {
  const std::string obs_object = Join(object, "observations");
  Handle obs = OpenGroup(s, episode, "observations", obs_object);
  std::vector<hsize_t> dims;
  for (const std::string& type : LinkNames(s, obs.get(), obs_object)) {
    std::vector<uint8_t> bytes = ReadDataset<uint8_t>(s, obs.get(), obs_object, type, &dims);
    const std::string where = Join(obs_object, type);
    if (dims.size() != 4 || dims[0] != n + 1) {
      s.Fail(where,
             "shape " + FormatShape(dims) + ", expected (" + std::to_string(n + 1) + ", H, W, C)");
    }
    const auto too_big = static_cast<hsize_t>(std::numeric_limits<int>::max());
    if (dims[1] > too_big || dims[2] > too_big || dims[3] > too_big)
      s.Fail(where, "image too large");
    if (e->observations.empty()) {
      e->height = static_cast<int>(dims[1]);
      e->width = static_cast<int>(dims[2]);
    } else if (dims[1] != static_cast<hsize_t>(e->height) ||
               dims[2] != static_cast<hsize_t>(e->width)) {
      s.Fail(where, "shape " + FormatShape(dims) + ", other observations are " +
                        std::to_string(e->height) + "x" + std::to_string(e->width));
    }
    e->channels[type] = static_cast<int>(dims[3]);
    e->observations[type] = std::move(bytes);
  }
}

DemoEpisode ReadEpisode(const Site& s, hid_t file, const std::string& name, int index) {
  Handle group = OpenGroup(s, file, name, name);
  DemoEpisode e;
  if (ReadIntAttribute(s, group.get(), name, "id") != index)
    s.Fail(name, "attribute 'id' is not " + std::to_string(index));
  ReadEpisodeAttributes(s, group.get(), name, &e);

  std::vector<hsize_t> dims;
  e.rewards = ReadDataset<float>(s, group.get(), name, "rewards", &dims);
  if (dims.size() != 1)
    s.Fail(Join(name, "rewards"), "shape " + FormatShape(dims) + ", expected (N,)");
  const hsize_t n = dims[0];
  if (ReadIntAttribute(s, group.get(), name, "total_steps") != static_cast<long long>(n)) {
    s.Fail(name,
           "attribute 'total_steps' is not " + std::to_string(n) + " (the length of rewards)");
  }
  e.actions = ReadDataset<float>(s, group.get(), name, "actions", &dims);
  RequireShape(s, Join(name, "actions"), dims, {n, 2});
  e.terminations = ReadDataset<uint8_t>(s, group.get(), name, "terminations", &dims);
  RequireShape(s, Join(name, "terminations"), dims, {n});
  e.truncations = ReadDataset<uint8_t>(s, group.get(), name, "truncations", &dims);
  RequireShape(s, Join(name, "truncations"), dims, {n});

  ReadObservations(s, group.get(), name, n, &e);

  const std::string infos_object = Join(name, "infos");
  Handle infos = OpenGroup(s, group.get(), "infos", infos_object);
  for (const std::string& info : LinkNames(s, infos.get(), infos_object)) {
    e.infos[info] = ReadDataset<float>(s, infos.get(), infos_object, info, &dims);
    RequireShape(s, Join(infos_object, info), dims, {n});
  }
  return e;
}

void CheckName(const std::string& field, const std::string& name) {
  EGADS_CHECK(!name.empty() && name != "." && name.find('/') == std::string::npos,
              field << " name '" << name << "' must be non-empty, not '.' and contain no '/'");
}

void CheckFlags(const char* field, const std::vector<uint8_t>& flags, size_t n) {
  EGADS_CHECK(flags.size() == n,
              field << " has " << flags.size() << " values, expected " << n << " (steps)");
  for (size_t i = 0; i < n; ++i) {
    EGADS_CHECK(flags[i] <= 1, field << "[" << i << "] = " << int(flags[i]) << ", expected 0 or 1");
  }
}

}  // namespace

void DemoEpisode::Validate() const {
  const size_t n = rewards.size();
  EGADS_CHECK(n < static_cast<size_t>(std::numeric_limits<int>::max()),
              "rewards has too many values: " << n);
  EGADS_CHECK(actions.size() == 2 * n,
              "actions has " << actions.size() << " values, expected " << 2 * n << " (2 per step)");
  for (size_t i = 0; i < actions.size(); ++i) {
    EGADS_CHECK(actions[i] >= -1.0f && actions[i] <= 1.0f,
                "actions[" << i << "] = " << actions[i] << " is not in [-1, 1]");
  }
  CheckFlags("terminations", terminations, n);
  CheckFlags("truncations", truncations, n);
  for (const auto& [name, values] : infos) {
    CheckName("infos", name);
    EGADS_CHECK(values.size() == n, "infos['" << name << "'] has " << values.size()
                                              << " values, expected " << n << " (steps)");
  }
  EGADS_CHECK(observations.size() == channels.size(), "observations has " << observations.size()
                                                                          << " types but channels "
                                                                          << channels.size());
  if (observations.empty()) return;
  EGADS_CHECK(height > 0 && width > 0,
              "height x width = " << height << "x" << width << ", expected > 0");
  for (const auto& [type, bytes] : observations) {
    CheckName("observations", type);
    const auto c = channels.find(type);
    EGADS_CHECK(c != channels.end(), "channels has no entry for observation type '" << type << "'");
    EGADS_CHECK(c->second > 0, "channels['" << type << "'] = " << c->second << ", expected > 0");
    const size_t expected =
        (n + 1) * static_cast<size_t>(height) * static_cast<size_t>(width) * c->second;
    EGADS_CHECK(bytes.size() == expected, "observations['" << type << "'] has " << bytes.size()
                                                           << " bytes, expected " << expected
                                                           << " ((steps+1)*H*W*C)");
  }
}

DatasetWriter::DatasetWriter(std::string path, nlohmann::json root_attributes)
    : path_(std::move(path)),
      tmp_path_(path_ + ".tmp"),
      root_attributes_(std::move(root_attributes)) {
  ValidateRootAttributes(root_attributes_);
  if (root_attributes_.is_null()) root_attributes_ = nlohmann::json::object();
  SilenceHdf5();
  file_ = H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) Site{tmp_path_, "a writable HDF5 file"}.FailHdf5("", "cannot create the file");
}

DatasetWriter::~DatasetWriter() {
  if (file_ >= 0) H5Fclose(file_);
  if (!closed_) {
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
  }
  H5Eclear2(H5E_DEFAULT);
}

void DatasetWriter::Add(const DemoEpisode& episode) {
  EGADS_CHECK(file_ >= 0, "DatasetWriter::Add on " << path_ << " after Close()");
  episode.Validate();
  SilenceHdf5();
  const std::string name = EpisodeName(episodes_);
  try {
    WriteEpisode(Site{tmp_path_, "a writable HDF5 file"}, file_, name, episode, episodes_);
  } catch (...) {
    H5Ldelete(file_, name.c_str(), H5P_DEFAULT);  // so a later Add can reuse the name
    H5Eclear2(H5E_DEFAULT);
    throw;
  }
  ++episodes_;
  steps_ += episode.steps();
}

void DatasetWriter::Close() {
  EGADS_CHECK(file_ >= 0,
              "DatasetWriter::Close on " << path_ << " called twice or after a failed Close()");
  SilenceHdf5();
  const Site s{tmp_path_, "a writable HDF5 file"};
  WriteAttribute(s, file_, "/", "total_episodes", episodes_, H5T_STD_I32LE);
  WriteAttribute(s, file_, "/", "total_steps", steps_, H5T_STD_I64LE);
  WriteAttribute(s, file_, "/", "format_version", std::string(kFormatVersion));
  for (const auto& [key, value] : root_attributes_.items())
    WriteJsonAttribute(s, file_, key, value);
  const herr_t status = H5Fclose(file_);  // flushes
  file_ = -1;
  s.Check(status, "", "cannot close the file");
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw IoError(path_, "a writable file", ec.message());
  closed_ = true;
}

DatasetInfo ReadDatasetInfo(const std::string& path) {
  SilenceHdf5();
  const Site s{path,
               std::string("an egads demo dataset (HDF5, format_version ") + kFormatVersion + ")"};
  Handle file = OpenForReading(s);
  DatasetInfo info;
  info.format_version = RequireFormat(s, file.get());
  const long long episodes = ReadIntAttribute(s, file.get(), "/", "total_episodes");
  if (episodes < 0 || episodes > std::numeric_limits<int>::max()) {
    s.Fail("/", "total_episodes = " + std::to_string(episodes));
  }
  info.episodes = static_cast<int>(episodes);
  info.steps = ReadIntAttribute(s, file.get(), "/", "total_steps");
  for (const std::string& name : AttributeNames(s, file.get(), "/")) {
    bool reserved = false;
    for (const char* r : kReservedRootAttributes) reserved = reserved || name == r;
    if (reserved) continue;
    nlohmann::json value = ReadJsonAttribute(s, file.get(), name);
    if (!value.is_null()) info.attributes[name] = std::move(value);
  }
  return info;
}

DemoEpisode ReadDemoEpisode(const std::string& path, int index) {
  SilenceHdf5();
  const std::string name = EpisodeName(index);
  const Site s{path, "an egads demo dataset with a valid " + name};
  Handle file = OpenForReading(s);
  RequireFormat(s, file.get());
  DemoEpisode episode = ReadEpisode(s, file.get(), name, index);
  try {
    episode.Validate();  // the values (flags 0/1, actions in range); shapes were checked above
  } catch (const std::logic_error& ex) {
    s.Fail(name, ex.what());
  }
  return episode;
}

}  // namespace egads::demo
