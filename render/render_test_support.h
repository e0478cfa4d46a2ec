// Helpers of the render tests (header only): decoding PNG and GIF bytes back
// into pixels, a stick-figure trial with known marker positions.
#pragma once

#include <cairo.h>
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/mocap/trial.h"
#include "render/colour.h"

namespace motion::render::test {

// A decoded PNG: size and 8-bit RGB(A) of any pixel.
class DecodedPng {
 public:
  explicit DecodedPng(const std::string& bytes) : bytes_(bytes) {
    surface_ = cairo_image_surface_create_from_png_stream(&DecodedPng::read, this);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("not a PNG");
  }
  ~DecodedPng() { cairo_surface_destroy(surface_); }
  DecodedPng(const DecodedPng&) = delete;
  DecodedPng& operator=(const DecodedPng&) = delete;

  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Colour at(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface_) + y * cairo_image_surface_get_stride(surface_);
    uint32_t px;
    std::memcpy(&px, row + 4 * x, 4);
    return {static_cast<uint8_t>((px >> 16) & 0xff), static_cast<uint8_t>((px >> 8) & 0xff),
            static_cast<uint8_t>(px & 0xff)};
  }
  int64_t count_not(const Colour& c) const {
    int64_t n = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x) n += at(x, y) == c ? 0 : 1;
    return n;
  }

 private:
  static cairo_status_t read(void* closure, unsigned char* data, unsigned int length) {
    auto* self = static_cast<DecodedPng*>(closure);
    if (self->pos_ + length > self->bytes_.size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, self->bytes_.data() + self->pos_, length);
    self->pos_ += length;
    return CAIRO_STATUS_SUCCESS;
  }
  std::string bytes_;
  std::size_t pos_ = 0;
  cairo_surface_t* surface_ = nullptr;
};

// A GIF read back with giflib's DGifSlurp.
class DecodedGif {
 public:
  explicit DecodedGif(const std::string& bytes) : bytes_(bytes) {
    int error = 0;
    gif_ = DGifOpen(this, &DecodedGif::read, &error);
    if (gif_ == nullptr) throw std::runtime_error(std::string("DGifOpen: ") + GifErrorString(error));
    if (DGifSlurp(gif_) != GIF_OK) throw std::runtime_error(std::string("DGifSlurp: ") + GifErrorString(gif_->Error));
  }
  ~DecodedGif() {
    int error = 0;
    DGifCloseFile(gif_, &error);
  }
  DecodedGif(const DecodedGif&) = delete;
  DecodedGif& operator=(const DecodedGif&) = delete;

  int width() const { return gif_->SWidth; }
  int height() const { return gif_->SHeight; }
  int frames() const { return gif_->ImageCount; }
  const SavedImage& frame(int i) const { return gif_->SavedImages[i]; }
  // The picture shown at frame `frame_index`: every image up to it drawn in
  // order over the previous ones (the writer's disposal is "do not dispose").
  Colour at(int frame_index, int x, int y) const {
    for (int i = frame_index; i >= 0; --i) {
      const SavedImage& f = frame(i);
      const GifImageDesc& d = f.ImageDesc;
      if (x < d.Left || y < d.Top || x >= d.Left + d.Width || y >= d.Top + d.Height) continue;
      const ColorMapObject* map = d.ColorMap != nullptr ? d.ColorMap : gif_->SColorMap;
      const GifColorType c = map->Colors[f.RasterBits[(y - d.Top) * d.Width + (x - d.Left)]];
      return {c.Red, c.Green, c.Blue};
    }
    throw std::runtime_error("pixel not covered by any frame");
  }
  int delay_cs(int frame_index) const {
    GraphicsControlBlock gcb;
    if (DGifSavedExtensionToGCB(gif_, frame_index, &gcb) != GIF_OK) return -1;
    return gcb.DelayTime;
  }
  bool loops() const {
    // The NETSCAPE2.0 block comes before the first image; giflib keeps it with
    // the first image's extensions (or the file's trailing ones).
    const auto has = [](int count, const ExtensionBlock* blocks) {
      for (int i = 0; i < count; ++i)
        if (blocks[i].Function == APPLICATION_EXT_FUNC_CODE && blocks[i].ByteCount == 11 &&
            std::memcmp(blocks[i].Bytes, "NETSCAPE2.0", 11) == 0)
          return true;
      return false;
    };
    return has(gif_->SavedImages[0].ExtensionBlockCount, gif_->SavedImages[0].ExtensionBlocks) ||
           has(gif_->ExtensionBlockCount, gif_->ExtensionBlocks);
  }

 private:
  static int read(GifFileType* gif, GifByteType* data, int length) {
    auto* self = static_cast<DecodedGif*>(gif->UserData);
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(length), self->bytes_.size() - self->pos_);
    std::memcpy(data, self->bytes_.data() + self->pos_, n);
    self->pos_ += n;
    return static_cast<int>(n);
  }
  std::string bytes_;
  std::size_t pos_ = 0;
  GifFileType* gif_ = nullptr;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Channels within `tolerance` of each other.
inline bool near(const Colour& a, const Colour& b, int tolerance = 3) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

inline ::testing::AssertionResult colour_near(const Colour& actual, const Colour& expected, int tolerance = 3) {
  if (near(actual, expected, tolerance)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "colour (" << int{actual.r} << ", " << int{actual.g} << ", " << int{actual.b}
                                       << ") != (" << int{expected.r} << ", " << int{expected.g} << ", "
                                       << int{expected.b} << ")";
}

// A standing figure with the 16 canonical markers at fixed places (metres),
// walking +x at speed_mps; frame f at t = f / rate.
inline Trial standing_figure(int64_t frames = 1, double rate_hz = 10, double speed_mps = 0) {
  const double base[kMarkerCount][3] = {
      {-0.05, 0.08, 1.70}, {0.05, 0.08, 1.70}, {-0.05, -0.05, 1.70}, {0.05, -0.05, 1.70},  // head
      {0.0, -0.05, 1.45},  {-0.20, 0.0, 1.40}, {0.20, 0.0, 1.40},                          // C7, shoulders
      {-0.12, 0.08, 0.95}, {0.12, 0.08, 0.95}, {-0.08, -0.08, 0.98}, {0.08, -0.08, 0.98},  // waist
      {-0.25, 0.30, 1.00}, {0.25, 0.30, 1.00},                                             // hands
      {-0.15, 0.10, 0.05}, {0.15, 0.10, 0.05},                                             // toes
      {0.0, 0.40, 1.05}};                                                                  // bowl
  Trial t = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, frames, rate_hz);
  t.id = "standing";
  for (int64_t f = 0; f < frames; ++f)
    for (int m = 0; m < kMarkerCount; ++m)
      for (int a = 0; a < 3; ++a)
        t.at(f, m, a) = base[m][a] + (a == 0 ? speed_mps * static_cast<double>(f) / rate_hz : 0.0);
  return t;
}

}  // namespace motion::render::test
