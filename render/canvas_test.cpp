#include "render/canvas.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace motion::render {
namespace {

using ::testing::HasSubstr;

TEST(CanvasTest, FormatFromTheExtension) {
  EXPECT_EQ(image_format_of("a/b.png"), ImageFormat::kPng);
  EXPECT_EQ(image_format_of("B.SVG"), ImageFormat::kSvg);
  EXPECT_EQ(image_format_of("x.Gif"), ImageFormat::kGif);
  try {
    image_format_of("out.jpg");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'out.jpg'"));
    EXPECT_THAT(e.what(), HasSubstr(".png, .svg or .gif"));
  }
  EXPECT_THROW(image_format_of("noextension"), std::invalid_argument);
}

TEST(CanvasTest, SizeLimits) {
  EXPECT_NO_THROW(check_image_size(1, 1, "x"));
  EXPECT_THROW(check_image_size(0, 10, "x"), std::invalid_argument);
  EXPECT_THROW(check_image_size(10, -1, "x"), std::invalid_argument);
  EXPECT_THROW(check_image_size(kMaxImageSide + 1, 10, "x"), std::invalid_argument);
  EXPECT_THROW(check_image_size(kMaxImageSide, kMaxImageSide, "x"), std::invalid_argument);
  EXPECT_THROW(Canvas(ImageFormat::kGif, 10, 10), std::invalid_argument);
}

TEST(CanvasTest, PngAndSvgBytesHaveTheSize) {
  Canvas png(ImageFormat::kPng, 37, 21);
  cairo_set_source_rgb(png.context(), 1, 0, 0);
  cairo_paint(png.context());
  const test::DecodedPng decoded(png.finish());
  EXPECT_EQ(decoded.width(), 37);
  EXPECT_EQ(decoded.height(), 21);
  EXPECT_EQ(decoded.at(5, 5), (Colour{255, 0, 0}));
  EXPECT_THROW(png.finish(), std::logic_error);

  Canvas svg(ImageFormat::kSvg, 300, 200);
  cairo_rectangle(svg.context(), 10, 10, 20, 20);
  cairo_fill(svg.context());
  const std::string text = svg.finish();
  EXPECT_THAT(text, HasSubstr("<svg"));
  EXPECT_THAT(text, HasSubstr("width=\"300px\""));
  EXPECT_THAT(text, HasSubstr("height=\"200px\""));
}

}  // namespace
}  // namespace motion::render
