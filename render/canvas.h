// A cairo drawing surface that becomes the bytes of a picture file: a PNG
// (ARGB image surface) or an SVG (vector surface, pixel units). GIF frames
// are drawn on PNG-kind canvases and encoded by gif_writer.h. Files are
// written atomically (core/io/atomic_file.h).
#pragma once

#include <cairo.h>

#include <cstdint>
#include <string>

namespace motion::render {

enum class ImageFormat { kPng, kSvg, kGif };

// By the extension of `path`, any case: .png, .svg, .gif; anything else
// throws std::invalid_argument naming the path.
ImageFormat image_format_of(const std::string& path);

inline constexpr int kMaxImageSide = 16384;                   // pixels
inline constexpr int64_t kMaxImagePixels = int64_t{1} << 27;  // 128 Mpx (512 MiB of ARGB)

// Throws std::invalid_argument ("<what>: ...") unless 1 <= width, height <=
// kMaxImageSide and width x height <= kMaxImagePixels.
void check_image_size(int width, int height, const std::string& what);

class Canvas {
 public:
  // kPng: an ARGB32 image surface cleared to transparent; kSvg: an SVG 1.1
  // surface in pixel units. kGif is not a canvas format (std::invalid_argument).
  Canvas(ImageFormat format, int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* context() { return cr_; }
  cairo_surface_t* surface() { return surface_; }
  int width() const { return width_; }
  int height() const { return height_; }
  ImageFormat format() const { return format_; }

  // Finishes the drawing and returns the file's bytes (PNG or SVG). Throws
  // std::runtime_error with cairo's message if drawing or encoding failed.
  // The canvas cannot be drawn on afterwards.
  std::string finish();
  // Flushed ARGB32 pixels of a PNG-kind canvas (premultiplied, native-endian
  // 32-bit words, `stride()` bytes per row).
  const unsigned char* pixels();
  int stride() const;

 private:
  ImageFormat format_;
  int width_, height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::string svg_bytes_;
  bool finished_ = false;
};

// Atomic write of a finished picture; std::runtime_error naming the path.
void write_picture_file(const std::string& path, const std::string& bytes);

}  // namespace motion::render
