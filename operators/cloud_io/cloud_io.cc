// The only translation unit that includes PCL's I/O headers (they are slow to compile).
#include "operators/cloud_io/cloud_io.h"

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <tiffio.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace deixis::ingest {

namespace {

// The largest cloud deixis reads: 16k x 16k points (a 640x480 frame is 0.3 M).
constexpr uint64_t kMaxSide = 16384, kMaxPoints = 64ull << 20;

// PCL's reader trusts the header: a zero-length or random file crashes it, and WIDTH, HEIGHT,
// COUNT or a compressed size of billions make it allocate gigabytes. The header is checked here
// against itself and against the file's size before PCL sees the file.
Status CheckPcdHeader(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (std::filesystem::is_directory(path, ec))
      return InvalidArgument(fmt::format("{}: is a folder, not a PCD file", path));
    return NotFound(fmt::format("{}: no such file", path));
  }
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(fmt::format("{}: cannot open", path));
  auto bad = [&](const std::string& why) {
    return DataLoss(fmt::format("{}: not a valid PCD file: {}", path, why));
  };
  uint64_t width = 0, height = 0, points = 0, step = 0;
  size_t fields = 0;
  std::vector<uint64_t> sizes, counts;
  std::string data;
  std::string line;
  for (int lines = 0; data.empty(); ++lines) {
    if (lines > 64 || !std::getline(in, line)) return bad("no DATA line in the header");
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    auto numbers = [&](std::vector<uint64_t>* v) {
      v->clear();
      for (std::string t; ls >> t;) {
        char* end = nullptr;
        errno = 0;
        const unsigned long long x = std::strtoull(t.c_str(), &end, 10);
        if (*end != '\0' || errno != 0 || t[0] == '-') return false;
        v->push_back(x);
      }
      return true;
    };
    std::vector<uint64_t> v;
    if (key == "FIELDS") {
      std::string f;
      fields = 0;
      while (ls >> f) ++fields;
    } else if (key == "SIZE") {
      if (!numbers(&sizes)) return bad("SIZE is not a list of byte counts");
    } else if (key == "COUNT") {
      if (!numbers(&counts)) return bad("COUNT is not a list of counts");
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (!numbers(&v) || v.size() != 1) return bad(key + " is not one non-negative integer");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v[0];
    } else if (key == "DATA") {
      ls >> data;
      if (data != "ascii" && data != "binary" && data != "binary_compressed")
        return bad("DATA '" + data + "'");
    } else if (key != "VERSION" && key != "TYPE" && key != "VIEWPOINT") {
      std::string shown = line.substr(0, 40);
      for (char& ch : shown)
        if (static_cast<unsigned char>(ch) < 32 || static_cast<unsigned char>(ch) > 126) ch = '?';
      return bad("unknown header line '" + shown + "'");
    }
  }
  if (fields == 0 || sizes.size() != fields || (!counts.empty() && counts.size() != fields))
    return bad("FIELDS, SIZE and COUNT do not match");
  if (height == 0) height = 1;
  if (width == 0 || width > kMaxSide * kMaxSide || height > kMaxSide || width * height > kMaxPoints)
    return bad(
        fmt::format("WIDTH x HEIGHT {} x {} (at most {} points)", width, height, kMaxPoints));
  if (points != 0 && points != width * height)
    return bad(fmt::format("POINTS {} is not WIDTH x HEIGHT", points));
  for (size_t i = 0; i < fields; ++i) {
    const uint64_t c = counts.empty() ? 1 : counts[i];
    if (sizes[i] == 0 || sizes[i] > 8 || c == 0 || c > 4096)
      return bad("a field's SIZE or COUNT is out of range");
    step += sizes[i] * c;
  }
  const uint64_t header = static_cast<uint64_t>(in.tellg());
  const uint64_t body = file_size > header ? file_size - header : 0;
  const uint64_t need = width * height * step;
  if (data == "binary" && body < need)
    return bad(fmt::format("{} bytes of points declared, {} in the file", need, body));
  if (data == "ascii" && body < width * height)
    return bad(fmt::format("{} points declared in {} bytes of text", width * height, body));
  if (data == "binary_compressed") {
    uint32_t sz[2] = {0, 0};
    if (!in.read(reinterpret_cast<char*>(sz), sizeof sz)) return bad("no compressed sizes");
    if (sz[0] == 0 || sz[0] > body - sizeof sz)
      return bad(fmt::format("compressed size {} in {} bytes", sz[0], body));
    if (sz[1] != need)
      return bad(fmt::format("uncompressed size {} for {} bytes of points", sz[1], need));
  }
  return OkStatus();
}

}  // namespace

Status LoadPcd(const std::string& path, Cloud* out) {
  DEIXIS_RETURN_IF_ERROR(CheckPcdHeader(path));
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  try {
    if (reader.read(path, blob) < 0)
      return DataLoss(fmt::format("{}: not a readable PCD file", path));
  } catch (const std::exception& e) {
    return DataLoss(fmt::format("{}: not a readable PCD file: {}", path, e.what()));
  }
  int ix = -1, iy = -1, iz = -1, il = -1;
  for (size_t i = 0; i < blob.fields.size(); ++i) {
    const auto& f = blob.fields[i];
    if (f.name == "x") ix = static_cast<int>(i);
    if (f.name == "y") iy = static_cast<int>(i);
    if (f.name == "z") iz = static_cast<int>(i);
    if (f.name == "label") il = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) return DataLoss(fmt::format("{}: no x, y, z fields", path));
  for (int i : {ix, iy, iz})
    if (blob.fields[i].datatype != pcl::PCLPointField::FLOAT32)
      return DataLoss(fmt::format("{}: field {} is not a 32-bit float", path, blob.fields[i].name));
  if (il >= 0 && blob.fields[il].datatype != pcl::PCLPointField::UINT32 &&
      blob.fields[il].datatype != pcl::PCLPointField::INT32)
    return DataLoss(fmt::format("{}: field label is not a 32-bit integer", path));
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step)
    return DataLoss(fmt::format("{}: truncated data", path));
  *out = Cloud{};
  out->width = static_cast<int>(blob.width);
  out->height = static_cast<int>(blob.height);
  out->points.resize(n);
  if (il >= 0) out->labels.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const uint8_t* p = blob.data.data() + k * blob.point_step;
    float x, y, z;
    std::memcpy(&x, p + blob.fields[ix].offset, 4);
    std::memcpy(&y, p + blob.fields[iy].offset, 4);
    std::memcpy(&z, p + blob.fields[iz].offset, 4);
    out->points[k] = {x, -y, z};
    if (il >= 0) std::memcpy(&out->labels[k], p + blob.fields[il].offset, 4);
  }
  return OkStatus();
}

Status LoadDepthTiff(const std::string& path, DepthImage* out) {
  TIFFSetWarningHandler(nullptr);
  TIFF* t = TIFFOpen(path.c_str(), "r");
  if (t == nullptr) return NotFound(fmt::format("{}: cannot open as TIFF", path));
  uint32_t w = 0, h = 0;
  uint16_t bits = 0, spp = 1;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetField(t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
  if (bits != 16 || spp != 1 || w == 0 || h == 0 || w > kMaxSide || h > kMaxSide ||
      static_cast<uint64_t>(w) * h > kMaxPoints) {
    TIFFClose(t);
    return DataLoss(fmt::format(
        "{}: {}x{}, {} bits x {} samples; a depth image is 16 bits x 1, at most {} pixels a side",
        path, w, h, bits, spp, kMaxSide));
  }
  *out = DepthImage{static_cast<int>(w), static_cast<int>(h),
                    std::vector<uint16_t>(static_cast<size_t>(w) * h)};
  for (uint32_t row = 0; row < h; ++row)
    if (TIFFReadScanline(t, out->depth_mm.data() + static_cast<size_t>(row) * w, row) < 0) {
      TIFFClose(t);
      return DataLoss(fmt::format("{}: cannot read row {}", path, row));
    }
  TIFFClose(t);
  return OkStatus();
}

}  // namespace deixis::ingest
