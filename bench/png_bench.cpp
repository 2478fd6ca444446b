// PNG on one thread. Decoding photos: the project's reader (scene/png_reader.h, as DecodePhotos
// uses it) against OpenImageIO reading the same rows in strips of 64 (as DecodePhotos did before).
// Encoding an atlas page of the first photo's pixels as Bake does (up filter, level 1): the
// project's encoder (scene/png_writer.h) against OpenImageIO with libpng and zlib.
// Results: docs/results.md ("PNG photos read by the project's reader").
//
//   utexgen_png_bench [--photos DIR] [benchmark flags]
//
// Without --photos, one 1280 x 960 photo-like RGB PNG is written to a temporary folder (OIIO's
// default compression); with it, the first 30 PNGs of DIR (e.g. a synth scene's images/).

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "scene/png_reader.h"
#include "scene/png_writer.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> g_photos;

fs::path write_photo_like_png() {
  const fs::path file = fs::temp_directory_path() / "utexgen_png_bench.png";
  const int w = 1280, h = 960;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  std::mt19937 rng(1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)  // smooth gradients with sensor-like noise
        rgb[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
            static_cast<std::uint8_t>(std::clamp((x / 6 + y / 5 + 40 * c) % 256 + static_cast<int>(rng() % 7) - 3, 0, 255));
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out || !out->open(file.string(), OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8)) ||
      !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close()) {
    std::cerr << "cannot write " << file << ": " << OIIO::geterror() << "\n";
    std::exit(1);
  }
  return file;
}

void BM_ProjectReader(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    auto png = utx::scene::PngReader::open(g_photos[i++ % g_photos.size()]);
    if (!png) {
      state.SkipWithError("a PNG the reader leaves to OpenImageIO");
      return;
    }
    png->decode();
    benchmark::DoNotOptimize(png->row(png->height() - 1)[0]);
  }
}

void BM_OpenImageIoStrips(benchmark::State& state) {
  std::size_t i = 0;
  std::vector<std::uint8_t> strip;
  for (auto _ : state) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(g_photos[i++ % g_photos.size()].string(), &config);
    if (!in) {
      state.SkipWithError("OpenImageIO cannot open a photo");
      return;
    }
    const OIIO::ImageSpec& spec = in->spec();
    strip.resize(spec.scanline_bytes(true) * 64);
    for (int y = 0; y < spec.height; y += 64)
      if (!in->read_native_scanlines(0, 0, y, std::min(spec.height, y + 64), 0, strip.data())) {
        state.SkipWithError("OpenImageIO cannot read a photo");
        return;
      }
    benchmark::DoNotOptimize(strip[0]);
  }
}

std::vector<std::uint8_t> first_photo_pixels(int* width, int* height) {
  auto png = utx::scene::PngReader::open(g_photos.front());
  if (!png || png->channels() != 3 || png->sample_bytes() != 1) return {};
  png->decode();
  *width = png->width();
  *height = png->height();
  std::vector<std::uint8_t> pixels;
  for (int y = 0; y < png->height(); ++y) pixels.insert(pixels.end(), png->row(y), png->row(y) + png->row_bytes());
  return pixels;
}

void BM_ProjectWriter(benchmark::State& state) {
  int w = 0, h = 0;
  const auto pixels = first_photo_pixels(&w, &h);
  if (pixels.empty()) return state.SkipWithError("the first photo is not 8-bit RGB");
  std::size_t bytes = 0;
  for (auto _ : state) bytes = utx::scene::encode_png8(w, h, 3, pixels, 1).size();
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_OpenImageIoWriter(benchmark::State& state) {
  int w = 0, h = 0;
  const auto pixels = first_photo_pixels(&w, &h);
  if (pixels.empty()) return state.SkipWithError("the first photo is not 8-bit RGB");
  std::size_t bytes = 0;
  for (auto _ : state) {
    OIIO::Filesystem::IOVecOutput memory;
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x20);  // libpng's PNG_FILTER_UP
    auto out = OIIO::ImageOutput::create("page.png");
    if (!out || !out->set_ioproxy(&memory) || !out->open("page.png", spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
      return state.SkipWithError("OpenImageIO cannot encode the page");
    bytes = memory.buffer().size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  fs::path folder;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--photos") == 0 && i + 1 < argc) folder = argv[++i];
    else rest.push_back(argv[i]);
  }
  if (folder.empty()) {
    g_photos.push_back(write_photo_like_png());
  } else {
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.path().extension() == ".png") g_photos.push_back(entry.path());
    std::sort(g_photos.begin(), g_photos.end());
    if (g_photos.size() > 30) g_photos.resize(30);
    if (g_photos.empty()) {
      std::cerr << "no .png in " << folder << "\n";
      return 1;
    }
  }
  int rest_count = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_count, rest.data());
  benchmark::RegisterBenchmark("png_decode/project_reader", BM_ProjectReader)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("png_decode/openimageio_strips", BM_OpenImageIoStrips)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("png_encode/project_writer", BM_ProjectWriter)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("png_encode/openimageio_libpng", BM_OpenImageIoWriter)->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
