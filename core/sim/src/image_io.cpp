#include "pats/sim/image_io.hpp"

#include <png.h>

#include <array>
#include <cstdio>
#include <memory>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

constexpr int kBitDepth = 8;
constexpr int kChannels = 3;

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

// Colours distinct enough to tell up to a dozen objects apart at a glance.
constexpr std::array<std::array<std::uint8_t, 3>, 12> kPalette = {{{230, 25, 75},
                                                                    {60, 180, 75},
                                                                    {255, 225, 25},
                                                                    {0, 130, 200},
                                                                    {245, 130, 48},
                                                                    {145, 30, 180},
                                                                    {70, 240, 240},
                                                                    {240, 50, 230},
                                                                    {210, 245, 60},
                                                                    {250, 190, 212},
                                                                    {0, 128, 128},
                                                                    {170, 110, 40}}};

}  // namespace

void writePng(const std::filesystem::path& path, const ColorImage& image) {
  const auto expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * kChannels;
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != expected) {
    throw SimError("writePng: image size does not match its pixel buffer");
  }
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw SimError("cannot write " + path.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw SimError("libpng: out of memory");
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and the end.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw SimError("libpng failed writing " + path.string());
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height),
               kBitDepth, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const auto stride = static_cast<std::size_t>(image.width) * kChannels;
  for (int row = 0; row < image.height; ++row) {
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(row) * stride);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

ColorImage colorize(const SegmentationImage& segmentation) {
  ColorImage out;
  out.width = segmentation.width;
  out.height = segmentation.height;
  out.rgb.assign(segmentation.labels.size() * kChannels, 0);
  for (std::size_t i = 0; i < segmentation.labels.size(); ++i) {
    const auto label = segmentation.labels[i];
    if (label == SegmentationImage::kNoObject) continue;
    const auto& colour = kPalette[static_cast<std::size_t>(label) % kPalette.size()];
    for (int c = 0; c < kChannels; ++c) out.rgb[i * kChannels + static_cast<std::size_t>(c)] = colour[static_cast<std::size_t>(c)];
  }
  return out;
}

}  // namespace pats::sim
