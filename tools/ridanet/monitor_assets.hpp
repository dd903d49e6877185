// The monitor page's files, embedded into the binary at build time (tools/monitor/embed.cmake
// writes monitor_assets.cpp from tools/monitor/web/ and uPlot's dist files from npm), so the
// page needs nothing beyond the host: no CDN, no files beside the binary.
#pragma once

#include <cstddef>
#include <string_view>

namespace ridanet::cli {

struct MonitorAsset {
  const char* path;  // URL path, e.g. "/index.html"
  const char* mime;
  const unsigned char* data;
  std::size_t size;
  std::string_view body() const { return {reinterpret_cast<const char*>(data), size}; }
};

extern const MonitorAsset kMonitorAssets[];
extern const std::size_t kMonitorAssetCount;

}  // namespace ridanet::cli
