// Animated GIF output with giflib: cairo's ARGB32 frames quantised to one
// fixed global palette (GifPalette), each with its own delay, looping for
// ever (NETSCAPE2.0 application extension). The first frame is stored whole;
// each later one only as the smallest rectangle that differs from the frame
// before (drawn over it: disposal "do not dispose"), which keeps a
// fixed-camera animation small. The file is built in memory; write it with
// write_picture_file (canvas.h).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "render/colour.h"

struct GifFileType;

namespace motion::render {

// Up to 256 colours and a nearest-colour lookup (squared RGB distance; the
// first of equally near entries wins; results are cached per 24-bit colour).
class GifPalette {
 public:
  explicit GifPalette(std::vector<Colour> colours);  // 1 .. 256 colours, else std::invalid_argument
  // The stick figure's colours, each blended with the background and the
  // floor in eighths (the shades of antialiased edges), and 16 greys.
  static GifPalette for_figures();

  const std::vector<Colour>& colours() const { return colours_; }
  uint8_t nearest(uint8_t r, uint8_t g, uint8_t b) const;

 private:
  std::vector<Colour> colours_;
  mutable std::unordered_map<uint32_t, uint8_t> cache_;
};

class GifWriter {
 public:
  // Throws std::invalid_argument for a bad size (canvas.h limits), std::runtime_error for a giflib failure.
  GifWriter(int width, int height, GifPalette palette);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  // One frame from cairo ARGB32 pixels (premultiplied, native-endian words;
  // a translucent pixel is composited over white); delay in 1/100 s (0 .. 65535).
  void add_frame(const unsigned char* argb, int stride, int delay_cs);
  int frames() const { return frames_; }
  // Closes the stream and returns the file's bytes; at least one frame is
  // needed (std::logic_error otherwise).
  std::string finish();

 private:
  void check(int status, const char* what);
  int width_, height_;
  GifPalette palette_;
  GifFileType* gif_ = nullptr;
  std::string bytes_;
  int frames_ = 0;
  std::vector<uint8_t> previous_, current_;  // palette indices of the last frame and this one
};

}  // namespace motion::render
