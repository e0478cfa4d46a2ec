#include "render/gif_writer.h"

#include <gif_lib.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "render/canvas.h"

namespace motion::render {
namespace {

int append_bytes(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)
      ->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length));
  return length;
}

Colour blend(const Colour& top, const Colour& under, double t) {
  const auto mix = [t](uint8_t a, uint8_t b) { return static_cast<uint8_t>(a * t + b * (1 - t) + 0.5); };
  return {mix(top.r, under.r), mix(top.g, under.g), mix(top.b, under.b)};
}

}  // namespace

GifPalette::GifPalette(std::vector<Colour> colours) : colours_(std::move(colours)) {
  if (colours_.empty() || colours_.size() > 256)
    throw std::invalid_argument("GIF palette: 1 .. 256 colours, not " + std::to_string(colours_.size()));
}

GifPalette GifPalette::for_figures() {
  std::vector<Colour> c(colours::kFigurePalette.begin(), colours::kFigurePalette.end());
  const auto add = [&c](const Colour& x) {
    for (const Colour& y : c)
      if (y == x) return;
    c.push_back(x);
  };
  for (const Colour& top : colours::kFigurePalette)
    for (const Colour& under : {colours::kBackground, colours::kFloor})
      for (int k = 1; k < 8; ++k) add(blend(top, under, k / 8.0));
  for (int k = 0; k < 16; ++k) {
    const auto v = static_cast<uint8_t>(17 * k);
    add({v, v, v});
  }
  return GifPalette(std::move(c));
}

uint8_t GifPalette::nearest(uint8_t r, uint8_t g, uint8_t b) const {
  const uint32_t key = (uint32_t{r} << 16) | (uint32_t{g} << 8) | b;
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  int best = 0;
  long best_d = -1;
  for (std::size_t i = 0; i < colours_.size(); ++i) {
    const long dr = long{r} - colours_[i].r, dg = long{g} - colours_[i].g, db = long{b} - colours_[i].b;
    const long d = dr * dr + dg * dg + db * db;
    if (best_d < 0 || d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  cache_.emplace(key, static_cast<uint8_t>(best));
  return static_cast<uint8_t>(best);
}

GifWriter::GifWriter(int width, int height, GifPalette palette)
    : width_(width), height_(height), palette_(std::move(palette)) {
  check_image_size(width, height, "GIF");
  int error = 0;
  gif_ = EGifOpen(&bytes_, append_bytes, &error);
  if (gif_ == nullptr) throw std::runtime_error(std::string("GIF: cannot start the encoder: ") + GifErrorString(error));
  EGifSetGifVersion(gif_, true);
  // The colour table's size must be a power of two (2 .. 256).
  int size = 2, bits = 1;
  while (size < static_cast<int>(palette_.colours().size())) {
    size *= 2;
    ++bits;
  }
  std::vector<GifColorType> table(static_cast<std::size_t>(size), GifColorType{0, 0, 0});
  for (std::size_t i = 0; i < palette_.colours().size(); ++i) {
    const Colour& c = palette_.colours()[i];
    table[i] = GifColorType{c.r, c.g, c.b};
  }
  ColorMapObject* map = GifMakeMapObject(size, table.data());
  if (map == nullptr) throw std::runtime_error("GIF: cannot make the colour map");
  const int status = EGifPutScreenDesc(gif_, width, height, bits, 0, map);
  GifFreeMapObject(map);
  check(status, "screen descriptor");
  // Loop for ever: NETSCAPE2.0, sub-block 1, loop count 0.
  check(EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE), "loop extension");
  check(EGifPutExtensionBlock(gif_, 11, "NETSCAPE2.0"), "loop extension");
  const unsigned char loop[3] = {1, 0, 0};
  check(EGifPutExtensionBlock(gif_, 3, loop), "loop extension");
  check(EGifPutExtensionTrailer(gif_), "loop extension");
  previous_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  current_.resize(previous_.size());
}

GifWriter::~GifWriter() {
  if (gif_ != nullptr) {
    int error = 0;
    EGifCloseFile(gif_, &error);
  }
}

void GifWriter::check(int status, const char* what) {
  if (status == GIF_OK) return;
  const int error = gif_ != nullptr ? gif_->Error : 0;
  throw std::runtime_error(std::string("GIF: writing the ") + what + " failed: " + GifErrorString(error));
}

void GifWriter::add_frame(const unsigned char* argb, int stride, int delay_cs) {
  if (gif_ == nullptr) throw std::logic_error("GIF: add_frame after finish");
  if (delay_cs < 0 || delay_cs > 65535) throw std::invalid_argument("GIF: frame delay must be 0 .. 65535 cs");
  const auto w = static_cast<std::size_t>(width_);
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = argb + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < width_; ++x) {
      uint32_t px;
      std::memcpy(&px, row + 4 * x, 4);
      const uint32_t a = px >> 24, white = 255 - a;  // premultiplied over white
      const auto r = static_cast<uint8_t>(((px >> 16) & 0xff) + white);
      const auto g = static_cast<uint8_t>(((px >> 8) & 0xff) + white);
      const auto b = static_cast<uint8_t>((px & 0xff) + white);
      current_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)] = palette_.nearest(r, g, b);
    }
  }
  // The rectangle that changed since the previous frame (all of the first).
  int x0 = 0, y0 = 0, x1 = width_ - 1, y1 = height_ - 1;
  if (frames_ > 0) {
    x0 = width_;
    y0 = height_;
    x1 = -1;
    y1 = -1;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        if (current_[i] == previous_[i]) continue;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    if (x1 < 0) x0 = x1 = y0 = y1 = 0;  // unchanged: one pixel, so the frame (and its delay) still counts
  }
  GraphicsControlBlock gcb;
  gcb.DisposalMode = DISPOSE_DO_NOT;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay_cs;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  const std::size_t n = EGifGCBToExtension(&gcb, ext);
  check(EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(n), ext), "frame's control block");
  check(EGifPutImageDesc(gif_, x0, y0, x1 - x0 + 1, y1 - y0 + 1, false, nullptr), "image descriptor");
  for (int y = y0; y <= y1; ++y)
    check(EGifPutLine(gif_, &current_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x0)], x1 - x0 + 1),
          "image data");
  previous_.swap(current_);
  ++frames_;
}

std::string GifWriter::finish() {
  if (gif_ == nullptr) throw std::logic_error("GIF: finish called twice");
  if (frames_ == 0) throw std::logic_error("GIF: no frame to write");
  int error = 0;
  const int status = EGifCloseFile(gif_, &error);  // frees gif_ either way
  gif_ = nullptr;
  if (status != GIF_OK)
    throw std::runtime_error(std::string("GIF: closing the stream failed: ") + GifErrorString(error));
  return std::move(bytes_);
}

}  // namespace motion::render
