#include "render/canvas.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace motion::render {
namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check_status(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string(what) + ": cairo: " + cairo_status_to_string(status));
}

}  // namespace

ImageFormat image_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".svg") return ImageFormat::kSvg;
  if (ext == ".gif") return ImageFormat::kGif;
  throw std::invalid_argument("'" + path + "': unknown picture format '" + ext + "' (use .png, .svg or .gif)");
}

void check_image_size(int width, int height, const std::string& what) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    throw std::invalid_argument(what + ": width and height must be 1 .. " + std::to_string(kMaxImageSide) +
                                " pixels, not " + std::to_string(width) + " x " + std::to_string(height));
  if (int64_t{width} * height > kMaxImagePixels)
    throw std::invalid_argument(what + ": " + std::to_string(width) + " x " + std::to_string(height) +
                                " is more than " + std::to_string(kMaxImagePixels) + " pixels");
}

Canvas::Canvas(ImageFormat format, int width, int height) : format_(format), width_(width), height_(height) {
  check_image_size(width, height, "canvas");
  switch (format) {
    case ImageFormat::kPng:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
      break;
    case ImageFormat::kSvg:
      surface_ = cairo_svg_surface_create_for_stream(append_to_string, &svg_bytes_, width, height);
      cairo_svg_surface_restrict_to_version(surface_, CAIRO_SVG_VERSION_1_1);
      cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
      break;
    case ImageFormat::kGif:
      throw std::invalid_argument("canvas: GIF is encoded from PNG-kind frames, not drawn directly");
  }
  check_status(cairo_surface_status(surface_), "canvas");
  cr_ = cairo_create(surface_);
  check_status(cairo_status(cr_), "canvas");
}

Canvas::~Canvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) cairo_surface_destroy(surface_);
}

std::string Canvas::finish() {
  if (finished_) throw std::logic_error("canvas: finish() called twice");
  finished_ = true;
  check_status(cairo_status(cr_), "drawing");
  std::string bytes;
  if (format_ == ImageFormat::kPng) {
    cairo_surface_flush(surface_);
    check_status(cairo_surface_write_to_png_stream(surface_, append_to_string, &bytes), "PNG encoding");
  } else {
    cairo_surface_finish(surface_);
    check_status(cairo_surface_status(surface_), "SVG encoding");
    bytes.swap(svg_bytes_);
  }
  return bytes;
}

const unsigned char* Canvas::pixels() {
  if (format_ != ImageFormat::kPng) throw std::logic_error("canvas: pixels() of a vector canvas");
  cairo_surface_flush(surface_);
  return cairo_image_surface_get_data(surface_);
}

int Canvas::stride() const { return format_ == ImageFormat::kPng ? cairo_image_surface_get_stride(surface_) : 0; }

void write_picture_file(const std::string& path, const std::string& bytes) { write_file_atomically(path, bytes); }

}  // namespace motion::render
