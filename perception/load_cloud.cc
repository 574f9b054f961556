#include "perception/load_cloud.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace perception {
namespace internal {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

// One scalar of a PCLPointCloud2 field, whatever its stored type.
double ReadScalar(const std::uint8_t* p, std::uint8_t datatype) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return get(std::int8_t{});
    case pcl::PCLPointField::UINT8:
      return get(std::uint8_t{});
    case pcl::PCLPointField::INT16:
      return get(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return get(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return get(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return get(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32:
      return get(float{});
    case pcl::PCLPointField::FLOAT64:
      return get(double{});
    default:
      return std::nan("");
  }
}

size_t DataTypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32:
      return 4;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

// Copies the x, y, z fields of a generic cloud (any field order, extra fields ignored), dropping
// non-finite points and points beyond kMaxCoordinate. Checks that the data really holds
// width * height points.
void ExtractXyz(const std::string& path, const pcl::PCLPointCloud2& c, LoadResult* r) {
  const pcl::PCLPointField* f[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (const auto& field : c.fields) {
    for (int k = 0; k < 3; ++k) {
      if (field.name == names[k]) f[k] = &field;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (f[k] == nullptr) Fail(path, std::string("no '") + names[k] + "' field");
    const size_t size = DataTypeSize(f[k]->datatype);
    if (size == 0 || f[k]->offset + size > c.point_step) {
      Fail(path, std::string("field '") + names[k] + "' has an unsupported type or offset");
    }
  }
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.row_step < static_cast<size_t>(c.point_step) * c.width ||
      c.data.size() < static_cast<size_t>(c.row_step) * c.height) {
    Fail(path, "truncated: the data holds " + std::to_string(c.data.size()) + " bytes, " +
                   std::to_string(n) + " points need " +
                   std::to_string(static_cast<size_t>(c.point_step) * n));
  }
  // The colour field, if any: 4 bytes, blue in the lowest (PCL packs rgb and rgba so).
  const pcl::PCLPointField* rgb = nullptr;
  for (const auto& field : c.fields) {
    if ((field.name == "rgb" || field.name == "rgba") && DataTypeSize(field.datatype) == 4 &&
        field.count == 1 && field.offset + 4 <= c.point_step) {
      rgb = &field;
    }
  }
  r->points_read = n;
  r->cloud.points.reserve(n);
  if (rgb != nullptr) r->colors.reserve(n);
  for (std::uint32_t row = 0; row < c.height; ++row) {
    for (std::uint32_t col = 0; col < c.width; ++col) {
      const std::uint8_t* p = c.data.data() + static_cast<size_t>(row) * c.row_step +
                              static_cast<size_t>(col) * c.point_step;
      const Eigen::Vector3d q(ReadScalar(p + f[0]->offset, f[0]->datatype),
                              ReadScalar(p + f[1]->offset, f[1]->datatype),
                              ReadScalar(p + f[2]->offset, f[2]->datatype));
      if (!q.allFinite()) {
        ++r->non_finite_dropped;
      } else if (q.cwiseAbs().maxCoeff() > kMaxCoordinate) {
        ++r->far_dropped;
      } else {
        r->cloud.points.push_back(q.cast<float>());
        if (rgb != nullptr) {
          const std::uint8_t* b = p + rgb->offset;
          r->colors.push_back({b[2], b[1], b[0]});
        }
      }
    }
  }
}

// PCL keeps a field's COUNT in 32 bits and multiplies it by the size unchecked: a count past that
// wraps the point's size (a 12-point header asked for 51 GB). Descriptors use a few hundred.
constexpr size_t kMaxPcdCount = size_t{1} << 20;

// What a header may declare before PCL allocates for it, so that a small file cannot ask for
// gigabytes: at most kMaxCloudBytes of point data, and no more than the file can hold (binary:
// every byte; ASCII: at least a byte a point; binary_compressed: LZF expands at most ~100 times).
void CheckDeclaredSize(const std::string& path, size_t points, size_t point_bytes, int data_type) {
  std::error_code ec;
  const size_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) Fail(path, "cannot read its size: " + ec.message());
  const size_t ratio = data_type == 2 ? 100 : 1;
  const size_t per_point = data_type == 0 ? 1 : point_bytes;
  if (points > kMaxCloudBytes / point_bytes) {
    Fail(path, "the header declares " + std::to_string(points) + " points of " +
                   std::to_string(point_bytes) + " bytes, more than the " +
                   std::to_string(kMaxCloudBytes >> 20) + " MiB a cloud may hold");
  }
  if (points * per_point > ratio * file_bytes) {
    Fail(path, "the header declares " + std::to_string(points) + " points, more than its " +
                   std::to_string(file_bytes) + " bytes can hold (truncated or garbled header)");
  }
}

bool IsPcdSize(size_t size) { return size == 1 || size == 2 || size == 4 || size == 8; }

// The PCD header, read before PCL (whose readHeader already allocates for what it declares, and
// whose body readers trust it): FIELDS, SIZE, TYPE and COUNT must agree, one entry a field, each
// a size and type PCD has; the points (the larger of WIDTH x HEIGHT and POINTS) times the bytes a
// point takes must fit the cap and the file (CheckDeclaredSize); a compressed body's own sizes
// must match. A header without a DATA line is checked as ASCII (PCL then reports the DATA).
void CheckPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t width = 0, height = 1, points = 0, read = 0;
  std::vector<size_t> sizes, counts;
  std::vector<std::string> fields, types;
  int data = -1;
  std::streamoff body = -1;  // where the last DATA line ends
  bool ended = false;        // a line without a key was met
  // Lines are read as PCL's readHeader reads them: the key is the first word (any blank), matched
  // by its first letters ("SIZEx" is SIZE); values are split on blanks, tabs and '\r'; a later
  // line replaces an earlier one, DATA too; the header ends at the first line with no key.
  while (read < 65536 && std::getline(in, line)) {
    read += line.size() + 1;
    if (line.empty()) continue;
    std::string key;
    std::istringstream(line) >> key;
    std::vector<std::string> st;
    for (size_t at = 0; at < line.size();) {
      const size_t start = line.find_first_not_of(" \t\r", at);
      if (start == std::string::npos) break;
      const size_t end = std::min(line.find_first_of(" \t\r", start), line.size());
      st.push_back(line.substr(start, end - start));
      at = end;
    }
    if (key.rfind('#', 0) == 0) continue;
    const auto is = [&](const char* k) { return key.rfind(k, 0) == 0; };
    const auto number = [&](const std::string& token) {
      size_t v = 0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || end != token.data() + token.size()) {
        Fail(path,
             "PCD header " + key + ": '" + token.substr(0, 20) + "' is not a whole number >= 0");
      }
      return v;
    };
    // A float as PCL's stream reads it (a leading '+' allowed), finite.
    const auto real = [&](const std::string& token) {
      const size_t from = token.size() > 1 && token[0] == '+' ? 1 : 0;
      float v = 0;
      const auto [end, ec] = std::from_chars(token.data() + from, token.data() + token.size(), v);
      if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(v)) {
        Fail(path, "PCD header " + key + ": '" + token.substr(0, 20) + "' is not a finite number");
      }
      return v;
    };
    const auto numbers = [&] {
      std::vector<size_t> out;
      for (size_t i = 1; i < st.size(); ++i) out.push_back(number(st[i]));
      return out;
    };
    const auto one = [&] {
      if (st.size() != 2) Fail(path, "PCD header " + key + ": expected one number");
      return number(st[1]);
    };
    if (is("FIELDS") || is("COLUMNS")) {
      fields.assign(st.begin() + 1, st.end());
    } else if (is("SIZE")) {
      sizes = numbers();
      // PCL sizes the point at each SIZE line too (and allocates at POINTS with it), so each
      // line's sizes are checked as it comes, which keeps POINTS' bound below at 8 bytes a value.
      for (size_t i = 0; i < sizes.size(); ++i) {
        if (!IsPcdSize(sizes[i])) {
          Fail(path, "SIZE" + (i < fields.size() ? " of field '" + fields[i] + "'" : "") +
                         " must be 1, 2, 4 or 8; got " + std::to_string(sizes[i]));
        }
      }
    } else if (is("TYPE")) {
      types.assign(st.begin() + 1, st.end());
    } else if (is("COUNT")) {
      counts = numbers();
      // PCL sizes the point at each COUNT line and allocates at POINTS, with what the lines so
      // far say (a later line does not undo it): each line is bounded as it comes.
      for (size_t c : counts) {
        if (c > kMaxPcdCount) {
          Fail(path, "COUNT must be at most " + std::to_string(kMaxPcdCount) + "; got " +
                         std::to_string(c));
        }
      }
    } else if (is("WIDTH")) {
      width = one();
    } else if (is("HEIGHT")) {
      height = one();
    } else if (is("POINTS")) {
      points = one();
      size_t step = 0;  // at most 8 bytes an element
      for (size_t c : counts) step += 8 * c;
      step = std::max<size_t>(step, 8 * fields.size());
      if (step > 0 && points > kMaxCloudBytes / step) {
        Fail(path, "the header declares " + std::to_string(points) + " points of up to " +
                       std::to_string(step) + " bytes, more than the " +
                       std::to_string(kMaxCloudBytes >> 20) + " MiB a cloud may hold");
      }
    } else if (is("DATA")) {
      const std::string kind = st.size() > 1 ? st[1] : "";
      data = kind.rfind("binary_compressed", 0) == 0 ? 2 : kind.rfind("binary", 0) == 0 ? 1 : 0;
      body = in.tellg();
    } else if (is("VIEWPOINT")) {
      // PCL reads the seven values with a stream and leaves the ones after a bad one unset.
      if (st.size() != 8) {
        Fail(path, "PCD header VIEWPOINT: expected 7 numbers (tx ty tz qw qx qy qz); got " +
                       std::to_string(st.size() - 1));
      }
      for (size_t i = 1; i < st.size(); ++i) real(st[i]);
    } else if (!is("VERSION")) {
      ended = true;
      break;
    }
  }
  if (!ended && read >= 65536) Fail(path, "the PCD header is longer than 64 KiB");
  // Checked with or without a DATA line: PCL allocates at POINTS, before it looks for DATA.
  if (data < 0) data = 0;
  // PCL reads a header whose FIELDS, SIZE, TYPE and COUNT disagree and then copies past its
  // buffers: they are checked here, one entry per field, each a size and type PCD has.
  if (fields.empty()) Fail(path, "not a PCD file: the header has no FIELDS line");
  const auto per_field = [&](const char* key, size_t n, bool optional) {
    if ((n != 0 || !optional) && n != fields.size()) {
      Fail(path, std::string("the PCD header's ") + key + " has " + std::to_string(n) +
                     " entries for " + std::to_string(fields.size()) + " FIELDS");
    }
  };
  per_field("SIZE", sizes.size(), false);
  per_field("TYPE", types.size(), false);
  per_field("COUNT", counts.size(), true);
  for (size_t i = 0; i < fields.size(); ++i) {
    if (types[i] != "I" && types[i] != "U" && types[i] != "F") {
      Fail(path, "TYPE of field '" + fields[i] + "' must be I, U or F; got '" + types[i] + "'");
    }
    if (!counts.empty() && counts[i] == 0) {
      Fail(path, "COUNT of field '" + fields[i] + "' must be >= 1");
    }
  }
  size_t point_bytes = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    point_bytes += sizes[i] * (i < counts.size() ? counts[i] : 1);
  }
  const size_t cells = height > 0 && width > SIZE_MAX / height ? SIZE_MAX : width * height;
  const size_t declared = std::max(cells, points);
  CheckDeclaredSize(path, declared, std::max<size_t>(1, point_bytes), data);
  if (data != 2) return;
  // A compressed body starts with its compressed and uncompressed sizes; PCL allocates the
  // uncompressed size before it looks at the data, and reads the compressed size from the file.
  std::uint32_t sizes_le[2] = {0, 0};
  in.clear();
  if (body < 0 || !in.seekg(body) || !in.read(reinterpret_cast<char*>(sizes_le), sizeof sizes_le)) {
    Fail(path, "binary_compressed: the body has no sizes after the DATA line");
  }
  std::error_code ec;
  const auto file_bytes = static_cast<std::uintmax_t>(std::filesystem::file_size(path, ec));
  if (sizes_le[0] > file_bytes - static_cast<std::uintmax_t>(body) - sizeof sizes_le) {
    Fail(path, "binary_compressed: the body declares " + std::to_string(sizes_le[0]) +
                   " compressed bytes, more than the file holds");
  }
  if (sizes_le[1] != declared * point_bytes) {
    Fail(path, "binary_compressed: the body declares " + std::to_string(sizes_le[1]) +
                   " bytes uncompressed, but the header's " + std::to_string(declared) +
                   " points take " + std::to_string(declared * point_bytes));
  }
}

// The header as PCL parsed it, checked against what its body readers assume before they run:
// the fields lie one after another within a point, the data buffer holds WIDTH x HEIGHT points,
// and the body is in the file (a compressed body's own sizes included).
void CheckParsedPcdHeader(const std::string& path, const pcl::PCLPointCloud2& header, int data_type,
                          unsigned int data_idx) {
  std::uint64_t offset = 0;
  for (const pcl::PCLPointField& f : header.fields) {
    const std::uint64_t size = pcl::getFieldSize(f.datatype);
    if (size == 0 || f.count < 1 || f.offset != offset) {
      Fail(path, "PCD header: field '" + f.name + "' has no valid SIZE, TYPE and COUNT");
    }
    offset += size * f.count;
  }
  const std::uint64_t points = std::uint64_t{header.width} * header.height;
  if (offset != header.point_step || header.data.size() != points * header.point_step) {
    Fail(path, "PCD header: its fields take " + std::to_string(offset) + " bytes a point, for " +
                   std::to_string(points) + " points the reader holds " +
                   std::to_string(header.data.size()) + " bytes");
  }
  std::error_code ec;
  const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (data_type == 0) return;
  if (data_idx > file_bytes) Fail(path, "PCD header: DATA ends past the end of the file");
  const std::uint64_t body = file_bytes - data_idx;
  if (data_type == 1 && body < header.data.size()) {
    Fail(path, "truncated: the binary body has " + std::to_string(body) + " bytes of the " +
                   std::to_string(header.data.size()) + " the header declares");
  }
  if (data_type == 2) {
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    if (body < sizeof sizes || !in.seekg(data_idx) ||
        !in.read(reinterpret_cast<char*>(sizes), sizeof sizes)) {
      Fail(path, "binary_compressed: the body has no sizes after the DATA line");
    }
    if (sizes[0] > body - sizeof sizes || sizes[1] != header.data.size()) {
      Fail(path, "binary_compressed: the body declares " + std::to_string(sizes[0]) +
                     " bytes compressed and " + std::to_string(sizes[1]) +
                     " uncompressed; the file has " + std::to_string(body - sizeof sizes) +
                     " and the header's points take " + std::to_string(header.data.size()));
    }
  }
}

void ReadPcd(const std::string& path, LoadResult* r) {
  CheckPcdHeader(path);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(path, header, origin, orientation, version, data_type, data_idx) < 0) {
    Fail(path, "not a readable PCD header (garbled, or WIDTH x HEIGHT != POINTS)");
  }
  const size_t expected = static_cast<size_t>(header.width) * header.height;
  if (header.fields.empty()) Fail(path, "not a PCD file: the header has no FIELDS line");
  if (expected == 0) Fail(path, "the PCD header declares no points (WIDTH x HEIGHT = 0)");
  CheckParsedPcdHeader(path, header, data_type, data_idx);
  // The VIEWPOINT is not applied to the points (they stay in the file's frame); its origin is
  // where the sensor was in that frame (the PCD specification's sensor acquisition pose).
  pcl::PCLPointCloud2 cloud;
  if (reader.read(path, cloud, origin, orientation, version) < 0) {
    Fail(path, "PCL could not read the PCD data (truncated or corrupt " +
                   std::string(data_type == 0   ? "ascii"
                               : data_type == 1 ? "binary"
                                                : "binary_compressed") +
                   " body?)");
  }
  const size_t got = static_cast<size_t>(cloud.width) * cloud.height;
  if (got != expected) {
    Fail(path, "truncated: the header declares " + std::to_string(expected) + " points, " +
                   std::to_string(got) + " were read");
  }
  r->width = static_cast<int>(cloud.width);
  r->height = static_cast<int>(cloud.height);
  r->organized = cloud.height > 1;
  const Eigen::Vector3d o = origin.head<3>().cast<double>();
  if (!o.isZero()) r->sensor_origin = o;
  r->sensor_orientation = orientation.cast<double>();
  ExtractXyz(path, cloud, r);
}

// A vertex property as the header declares it.
struct PlyProperty {
  std::string type, name;
  bool list = false;
};

// PCL lays a vertex out in two passes that must agree: the header's properties make its fields,
// and each vertex is written property by property. A uchar red makes a 4-byte rgb field and
// writes nothing, a uchar blue writes rgb where the red was, alpha rewrites it, and a vertex list
// takes the first vertex's length for all of them. Any layout where the passes disagree makes PCL
// write past its buffer (an assertion in PCL, a crash without one) or into another field, so it
// is refused here, naming the property: the rules below keep every field where it is written.
void CheckPlyVertexLayout(const std::string& path, const std::vector<PlyProperty>& properties) {
  const PlyProperty* open_red = nullptr;  // a uchar red whose blue has not come yet
  int rgb_fields = 0;                     // rgb fields an alpha can still turn into rgba
  for (const PlyProperty& p : properties) {
    const auto fail = [&](const std::string& what) {
      Fail(path, "vertex property '" + p.name + "' " + what);
    };
    if (p.list) fail("is a list: a cloud's vertices hold single values");
    const bool byte = p.type == "uchar" || p.type == "uint8";  // PCL's colour type
    const std::string& n = p.name;
    if (byte && (n == "red" || n == "diffuse_red")) {
      if (open_red) fail("comes before '" + open_red->name + "' has its blue");
      open_red = &p;
      ++rgb_fields;
    } else if (byte && (n == "green" || n == "diffuse_green")) {
      if (!open_red) fail("comes without a uchar 'red' before it (colour is red, green, blue)");
    } else if (byte && (n == "blue" || n == "diffuse_blue")) {
      if (!open_red) fail("comes without a uchar 'red' before it (colour is red, green, blue)");
      open_red = nullptr;
    } else if (byte && n == "alpha") {
      if (rgb_fields == 0) fail("comes without a uchar red, green, blue before it");
      --rgb_fields;
    } else {
      if (open_red) {
        fail("comes between '" + open_red->name +
             "' and its blue (colour is uchar red, green, blue[, alpha] together)");
      }
    }
  }
  if (open_red) {
    Fail(path, "vertex property '" + open_red->name + "' has no blue after it (colour is red, " +
                   "green, blue)");
  }
}

bool IsPlyType(const std::string& t) {
  static const char* const kTypes[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                       "float", "double", "int8",    "uint8",  "int16", "uint16",
                                       "int32", "uint32", "float32", "float64"};
  return std::find(std::begin(kTypes), std::end(kTypes), t) != std::end(kTypes);
}

// The vertex count the PLY header declares (PCL's reader can stop short on a truncated file).
// PCL's PLY parser asserts on header lines it does not expect, so every line is checked to be
// one the PLY format has, word for word, before PCL sees the file.
long PlyHeaderVertexCount(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0)
    Fail(path, "not a PLY file (no 'ply' magic)");
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) Fail(path, "cannot read its size: " + ec.message());
  long vertices = -1;
  bool in_vertex = false, ended = false, any_element = false;
  // The cloud's shape as PCL sets it while it reads the header: obj_info num_cols and num_rows
  // (atoi, each line replacing the last), and at 'element vertex', when either is 0, COUNT x 1.
  std::uint32_t cols = 0, rows = 0;
  std::vector<PlyProperty> properties;
  for (int number = 2; !ended && std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> w;
    {
      std::istringstream ls(line);
      for (std::string word; ls >> word;) w.push_back(word);
    }
    const auto bad = [&](const std::string& what) {
      Fail(path,
           "header line " + std::to_string(number) + " '" + line.substr(0, 60) + "': " + what);
    };
    // PCL splits header lines on blanks and tabs only: other control characters, or a line
    // starting with a blank, make words it cannot match (and asserts on).
    const bool plain = std::all_of(line.begin(), line.end(),
                                   [](char c) { return c == '\t' || (c >= 0x20 && c < 0x7f); });
    if (w.empty() || !plain || line[0] == ' ' || line[0] == '\t') bad("not a PLY header line");
    const std::string& word = w[0];
    if (word == "end_header") {
      ended = true;
    } else if (word == "comment") {
    } else if (word == "format") {
      if (w.size() != 3) bad("expected 'format KIND VERSION'");
    } else if (word == "obj_info") {
      if (w.size() != 3) bad("expected 'obj_info KEY VALUE'");
      if (w[1] == "num_cols") cols = static_cast<std::uint32_t>(std::atoi(w[2].c_str()));
      if (w[1] == "num_rows") rows = static_cast<std::uint32_t>(std::atoi(w[2].c_str()));
    } else if (word == "element") {
      long count = -1;
      if (w.size() != 3 || !(std::istringstream(w[2]) >> count) || count < 0) {
        bad("expected 'element NAME COUNT'");
      }
      // PCL walks every instance of every element, with or without properties: each takes a
      // byte at least, so a count past the file's size is a false header (and an endless walk).
      if (static_cast<std::uintmax_t>(count) > file_bytes) {
        bad("COUNT " + std::to_string(count) + " is more than the file's " +
            std::to_string(file_bytes) + " bytes can hold");
      }
      any_element = true;
      in_vertex = w[1] == "vertex";
      if (in_vertex) {
        // PCL starts the cloud again at each: one, so that its points are the ones counted.
        if (vertices >= 0) bad("a second 'element vertex'");
        vertices = count;
        if (cols == 0 || rows == 0) {
          cols = static_cast<std::uint32_t>(count);
          rows = 1;
        }
      }
    } else if (word == "property") {
      if (!any_element) bad("a property before any element");
      const bool list = w.size() == 5 && w[1] == "list" && IsPlyType(w[2]) && IsPlyType(w[3]);
      if (!list && !(w.size() == 3 && IsPlyType(w[1]))) {
        bad("expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      }
      if (in_vertex) properties.push_back({list ? w[3] : w[1], w.back(), list});
    } else {
      bad("not a PLY header line");
    }
  }
  if (!ended) Fail(path, "the PLY header has no end_header");
  if (vertices < 0) Fail(path, "the PLY header has no 'element vertex' line before end_header");
  // PCL lays the vertices out as cols x rows and writes past that when there are more (an
  // obj_info line after 'element vertex' changes the shape too).
  if (std::uint64_t{cols} * rows != static_cast<std::uint64_t>(vertices)) {
    Fail(path, "obj_info num_cols x num_rows = " + std::to_string(std::uint64_t{cols} * rows) +
                   ", but the header declares " + std::to_string(vertices) + " vertices");
  }
  CheckPlyVertexLayout(path, properties);
  return vertices;
}

void ReadPlyFile(const std::string& path, LoadResult* r) {
  const long expected = PlyHeaderVertexCount(path);
  if (expected <= 0) Fail(path, "the PLY header declares no vertices");
  // At least 6 bytes a vertex (ASCII "0 0 0\n"; binary: 3 floats), and the cap.
  CheckDeclaredSize(path, static_cast<size_t>(expected), 6, 1);
  pcl::PLYReader reader;
  pcl::PCLPointCloud2 cloud;
  if (reader.read(path, cloud) < 0)
    Fail(path, "PCL could not read the PLY file (truncated or corrupt?)");
  const size_t got = static_cast<size_t>(cloud.width) * cloud.height;
  if (got != static_cast<size_t>(expected)) {
    Fail(path, "truncated: the header declares " + std::to_string(expected) + " vertices, " +
                   std::to_string(got) + " were read");
  }
  r->width = static_cast<int>(got);
  r->height = 1;
  r->organized = false;
  ExtractXyz(path, cloud, r);
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  return s.str();
}

}  // namespace
}  // namespace internal

bool LoadOptions::IsValid(std::string* error) const {
  if (units == "m" || units == "mm" || units == "auto") return true;
  if (error != nullptr)
    *error = "LoadOptions: units must be 'm', 'mm' or 'auto'; got '" + units + "'";
  return false;
}

std::string DetectUnits(const PointCloud& cloud, double* diagonal, double* median_spacing) {
  double diag = 0, spacing = 0;
  if (cloud.size() >= 2) {
    Eigen::AlignedBox3f box;
    for (const auto& p : cloud.points) box.extend(p);
    diag = box.diagonal().cast<double>().norm();

    auto pcl_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl_cloud->resize(cloud.size());
    for (size_t i = 0; i < cloud.size(); ++i) {
      (*pcl_cloud)[i].getVector3fMap() = cloud.points[i];
    }
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(pcl_cloud);
    constexpr size_t kSamples = 1000;
    constexpr int kNeighbours = 8;  // enough to step over a few coincident duplicates
    const size_t stride = std::max<size_t>(1, cloud.size() / kSamples);
    std::vector<double> d;
    std::vector<int> idx;
    std::vector<float> sq;
    for (size_t i = 0; i < cloud.size(); i += stride) {
      if (tree.nearestKSearch((*pcl_cloud)[i], kNeighbours, idx, sq) <= 0) continue;
      for (float s : sq) {
        if (s > 0) {
          d.push_back(std::sqrt(static_cast<double>(s)));
          break;
        }
      }
    }
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      spacing = d[d.size() / 2];
    }
  }
  if (diagonal != nullptr) *diagonal = diag;
  if (median_spacing != nullptr) *median_spacing = spacing;
  return diag > kMmMinDiagonal && spacing > kMmMinSpacing ? "mm" : "m";
}

LoadResult LoadCloud(const std::string& path, const LoadOptions& options) {
  using namespace internal;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) Fail(path, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "not a regular file");
  if (std::filesystem::file_size(path, ec) == 0) Fail(path, "empty file");
  if (!std::ifstream(path, std::ios::binary)) Fail(path, "cannot open for reading");

  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  LoadResult r;
  if (ext == ".pcd") {
    ReadPcd(path, &r);
  } else if (ext == ".ply") {
    ReadPlyFile(path, &r);
  } else {
    Fail(path, "unknown cloud format '" + ext + "' (expected .pcd or .ply)");
  }
  // kMaxCoordinate as the messages write it, "1e9".
  const std::string far = "1e" + std::to_string(std::lround(std::log10(kMaxCoordinate)));
  if (r.cloud.empty()) {
    Fail(path, "no finite points (" + std::to_string(r.points_read) + " read, all NaN or Inf" +
                   (r.far_dropped > 0 ? " or beyond " + far : "") + ")");
  }

  double diag = 0, spacing = 0;
  std::string why;
  if (options.units == "auto") {
    r.units_detected = DetectUnits(r.cloud, &diag, &spacing);
    why = " (auto: diagonal " + Fixed(diag, 3) + ", median spacing " + Fixed(spacing, 4) +
          " in file units)";
  } else {
    r.units_detected = options.units;
    why = " (given)";
  }
  if (r.units_detected == "mm") {
    for (auto& p : r.cloud.points) p = (p.cast<double>() * 1e-3).cast<float>();
    if (r.sensor_origin) *r.sensor_origin *= 1e-3;
  }
  r.message = path + ": " + std::to_string(r.points_read) + " points (" + std::to_string(r.width) +
              "x" + std::to_string(r.height) + (r.organized ? ", organized" : "") + "), " +
              std::to_string(r.non_finite_dropped) + " non-finite dropped, " +
              (r.far_dropped > 0 ? std::to_string(r.far_dropped) + " beyond " + far + " dropped, " : "") +
              std::to_string(r.cloud.size()) + " kept; units " + r.units_detected + why;
  if (r.sensor_origin) {
    r.message += "; VIEWPOINT origin [" + std::to_string(r.sensor_origin->x()) + ", " +
                 std::to_string(r.sensor_origin->y()) + ", " +
                 std::to_string(r.sensor_origin->z()) + "] m (the sensor)";
  }
  return r;
}

}  // namespace perception
