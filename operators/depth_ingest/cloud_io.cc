// The only translation unit that includes PCL's I/O headers (they are slow to compile).
#include "operators/depth_ingest/cloud_io.h"

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <tiffio.h>

#include <cstring>
#include <limits>

namespace deixis::ingest {

Status LoadPcd(const std::string& path, Cloud* out) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(path, blob) < 0) return DataLoss(fmt::format("{}: not a readable PCD file", path));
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
  if (il >= 0 && blob.fields[il].datatype != pcl::PCLPointField::UINT32 && blob.fields[il].datatype != pcl::PCLPointField::INT32)
    return DataLoss(fmt::format("{}: field label is not a 32-bit integer", path));
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step) return DataLoss(fmt::format("{}: truncated data", path));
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
  if (bits != 16 || spp != 1 || w == 0 || h == 0) {
    TIFFClose(t);
    return DataLoss(fmt::format("{}: {}x{}, {} bits x {} samples; a depth image is 16 bits x 1", path, w, h, bits, spp));
  }
  *out = DepthImage{static_cast<int>(w), static_cast<int>(h), std::vector<uint16_t>(static_cast<size_t>(w) * h)};
  for (uint32_t row = 0; row < h; ++row)
    if (TIFFReadScanline(t, out->depth_mm.data() + static_cast<size_t>(row) * w, row) < 0) {
      TIFFClose(t);
      return DataLoss(fmt::format("{}: cannot read row {}", path, row));
    }
  TIFFClose(t);
  return OkStatus();
}

}  // namespace deixis::ingest
