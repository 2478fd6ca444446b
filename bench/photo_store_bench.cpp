// The photo store on one thread: the same tile-like windows (256 x 256 at fixed pseudo-random
// places of each photo, photos visited in a shuffled order) read through a fresh ImageStore per
// iteration, its strips from
//   raw_copies      DecodedPhoto copies with raw strips (DecodePhotos/raw_rows),
//   deflate_copies  DecodedPhoto copies with deflated strips (DecodePhotos/compressed_strips on
//                   PNG, TIFF and progressive JPEG),
//   photo_file      the photo itself: JPEG rows through scene::JpegRows (compressed_strips on
//                   sequential JPEG), PNG through OpenImageIO from the top (no DecodePhotos).
// A strip cache of --cache-mib (default 64) keeps strips from being read once only. Before the
// runs it prints the photos' bytes, each kind of copy's bytes and the seconds it took to write.
// Results: docs/results.md ("Photo store").
//
//   utexgen_photo_store_bench --photos DIR [--count 6] [--cache-mib 64] [benchmark flags]

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "scene/decoded_photo.h"
#include "scene/image_store.h"

namespace {

namespace fs = std::filesystem;
using utx::scene::DecodedPhoto;
using utx::scene::ImageStore;
using utx::scene::PixelRect;

struct Photo {
  fs::path path;
  std::shared_ptr<const DecodedPhoto> raw, deflated;
  std::vector<PixelRect> windows;
};

std::vector<Photo> g_photos;
std::vector<std::pair<std::size_t, std::size_t>> g_order;  // (photo, window)
std::size_t g_cache_mib = 64;
fs::path g_scratch;

constexpr int kWindow = 256;
constexpr int kWindowsPerPhoto = 24;

std::shared_ptr<const DecodedPhoto> make_copy(const Photo& p, const std::string& suffix, DecodedPhoto::Codec codec,
                                              double* seconds) {
  const fs::path copy = g_scratch / (p.path.filename().string() + suffix);
  const auto start = std::chrono::steady_clock::now();
  auto made = DecodedPhoto::write(p.path, copy, 64, 0, codec);
  *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto* written = std::get_if<DecodedPhoto>(&made);
  if (!written) {
    std::cerr << "no copy of " << p.path << "\n";
    std::exit(1);
  }
  return std::make_shared<const DecodedPhoto>(std::move(*written));
}

void read_all(benchmark::State& state, int source) {  // 0 raw, 1 deflated, 2 the photo file
  std::size_t pixels = 0;
  for (auto _ : state) {
    ImageStore::Options options;
    options.cache_mib = g_cache_mib;
    ImageStore store(options);
    for (const Photo& p : g_photos) {
      if (source == 0) store.use_decoded_copy(p.path, p.raw);
      if (source == 1) store.use_decoded_copy(p.path, p.deflated);
    }
    for (const auto& [photo, window] : g_order) {
      const auto region = store.read_rgb(g_photos[photo].path, g_photos[photo].windows[window]);
      benchmark::DoNotOptimize(region.data().data());
      pixels += static_cast<std::size_t>(region.rect().width()) * region.rect().height();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * g_order.size()));
  state.counters["Mpixel/s"] = benchmark::Counter(static_cast<double>(pixels) / 1e6, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  fs::path folder;
  std::size_t count = 6;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--photos") == 0 && i + 1 < argc) folder = argv[++i];
    else if (std::strcmp(argv[i], "--count") == 0 && i + 1 < argc) count = std::stoul(argv[++i]);
    else if (std::strcmp(argv[i], "--cache-mib") == 0 && i + 1 < argc) g_cache_mib = std::stoul(argv[++i]);
    else rest.push_back(argv[i]);
  }
  if (folder.empty()) {
    std::cerr << "usage: utexgen_photo_store_bench --photos DIR [--count N] [--cache-mib M] [benchmark flags]\n";
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.size() > count) files.resize(count);
  if (files.empty()) {
    std::cerr << "no .jpg or .png in " << folder << "\n";
    return 1;
  }
  g_scratch = fs::temp_directory_path() / ("utexgen_photo_store_bench_" + std::to_string(std::random_device{}()));
  fs::create_directories(g_scratch);
  std::mt19937 random(3);
  std::uintmax_t photo_bytes = 0, raw_bytes = 0, deflated_bytes = 0;
  double raw_seconds = 0, deflated_seconds = 0;
  const ImageStore probe;
  for (const fs::path& file : files) {
    Photo p;
    p.path = file;
    const auto info = probe.info(file);
    for (int k = 0; k < kWindowsPerPhoto; ++k) {
      const int x0 = static_cast<int>(random() % static_cast<unsigned>(std::max(1, info.width - kWindow)));
      const int y0 = static_cast<int>(random() % static_cast<unsigned>(std::max(1, info.height - kWindow)));
      p.windows.push_back({x0, y0, x0 + kWindow, y0 + kWindow});
    }
    p.raw = make_copy(p, ".raw", DecodedPhoto::Codec::Raw, &raw_seconds);
    p.deflated = make_copy(p, ".deflated", DecodedPhoto::Codec::Deflate, &deflated_seconds);
    photo_bytes += fs::file_size(file);
    raw_bytes += p.raw->file_bytes();
    deflated_bytes += p.deflated->file_bytes();
    g_photos.push_back(std::move(p));
  }
  for (std::size_t p = 0; p < g_photos.size(); ++p)
    for (std::size_t w = 0; w < kWindowsPerPhoto; ++w) g_order.push_back({p, w});
  std::shuffle(g_order.begin(), g_order.end(), random);
  std::cerr << g_photos.size() << " photos: " << photo_bytes << " bytes; raw copies " << raw_bytes << " bytes ("
            << raw_seconds << " s to write); deflated copies " << deflated_bytes << " bytes (" << deflated_seconds
            << " s to write)\n";

  int rest_count = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_count, rest.data());
  benchmark::RegisterBenchmark("photo_windows/raw_copies", [](benchmark::State& s) { read_all(s, 0); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("photo_windows/deflate_copies", [](benchmark::State& s) { read_all(s, 1); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("photo_windows/photo_file", [](benchmark::State& s) { read_all(s, 2); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ignored;
  fs::remove_all(g_scratch, ignored);
  return 0;
}
