#include "render/gif_writer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "render/render_test_support.h"

namespace motion::render {
namespace {

// A solid ARGB32 frame.
std::vector<unsigned char> solid(int w, int h, const Colour& c) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w * h * 4));
  const uint32_t v = 0xff000000u | (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
  for (int i = 0; i < w * h; ++i) std::memcpy(&px[static_cast<std::size_t>(4 * i)], &v, 4);
  return px;
}

TEST(GifPaletteTest, DrawingColoursMapToThemselves) {
  const GifPalette p = GifPalette::for_figures();
  EXPECT_LE(p.colours().size(), 256u);
  for (const Colour& c : colours::kFigurePalette) EXPECT_EQ(p.colours()[p.nearest(c.r, c.g, c.b)], c);
  EXPECT_EQ(p.colours()[p.nearest(254, 255, 254)], colours::kBackground);
  EXPECT_THROW(GifPalette({}), std::invalid_argument);
  EXPECT_THROW(GifPalette(std::vector<Colour>(257)), std::invalid_argument);
}

TEST(GifWriterTest, FramesSizeDelaysAndLoopReadBackWithGiflib) {
  GifWriter w(24, 16, GifPalette::for_figures());
  const Colour seq[3] = {colours::kMeasured, colours::kInferred, colours::kBowl};
  for (int i = 0; i < 3; ++i) w.add_frame(solid(24, 16, seq[i]).data(), 24 * 4, 10 + i);
  EXPECT_EQ(w.frames(), 3);
  const test::DecodedGif gif(w.finish());
  EXPECT_EQ(gif.width(), 24);
  EXPECT_EQ(gif.height(), 16);
  ASSERT_EQ(gif.frames(), 3);
  EXPECT_TRUE(gif.loops());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(gif.at(i, 7, 9), seq[i]);
    EXPECT_EQ(gif.delay_cs(i), 10 + i);
  }
}

TEST(GifWriterTest, LaterFramesStoreOnlyTheChangedRectangle) {
  GifWriter w(20, 10, GifPalette::for_figures());
  std::vector<unsigned char> px = solid(20, 10, colours::kBackground);
  w.add_frame(px.data(), 80, 4);
  const uint32_t blue = 0xff000000u | (31u << 16) | (119u << 8) | 180u;
  std::memcpy(&px[static_cast<std::size_t>(4 * (3 * 20 + 5))], &blue, 4);  // (5, 3)
  std::memcpy(&px[static_cast<std::size_t>(4 * (6 * 20 + 8))], &blue, 4);  // (8, 6)
  w.add_frame(px.data(), 80, 4);
  w.add_frame(px.data(), 80, 4);  // unchanged
  const test::DecodedGif gif(w.finish());
  ASSERT_EQ(gif.frames(), 3);
  const GifImageDesc& d = gif.frame(1).ImageDesc;
  EXPECT_EQ(d.Left, 5);
  EXPECT_EQ(d.Top, 3);
  EXPECT_EQ(d.Width, 4);
  EXPECT_EQ(d.Height, 4);
  EXPECT_EQ(gif.frame(2).ImageDesc.Width, 1);
  EXPECT_EQ(gif.at(2, 5, 3), colours::kMeasured);
  EXPECT_EQ(gif.at(2, 8, 6), colours::kMeasured);
  EXPECT_EQ(gif.at(2, 19, 9), colours::kBackground);
  EXPECT_EQ(gif.at(0, 5, 3), colours::kBackground);
}

TEST(GifWriterTest, TranslucentPixelsAreCompositedOverWhite) {
  GifWriter w(2, 1, GifPalette::for_figures());
  const uint32_t clear[2] = {0, 0};
  w.add_frame(reinterpret_cast<const unsigned char*>(clear), 8, 5);
  const test::DecodedGif gif(w.finish());
  EXPECT_EQ(gif.at(0, 1, 0), colours::kBackground);
}

TEST(GifWriterTest, Misuse) {
  EXPECT_THROW(GifWriter(0, 5, GifPalette::for_figures()), std::invalid_argument);
  GifWriter empty(4, 4, GifPalette::for_figures());
  EXPECT_THROW(empty.finish(), std::logic_error);
  GifWriter w(4, 4, GifPalette::for_figures());
  EXPECT_THROW(w.add_frame(solid(4, 4, colours::kBone).data(), 16, -1), std::invalid_argument);
  w.add_frame(solid(4, 4, colours::kBone).data(), 16, 0);
  (void)w.finish();
  EXPECT_THROW(w.finish(), std::logic_error);
  EXPECT_THROW(w.add_frame(solid(4, 4, colours::kBone).data(), 16, 0), std::logic_error);
}

}  // namespace
}  // namespace motion::render
