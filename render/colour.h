// Colours of the pictures: 8-bit sRGB, so a drawn colour can be checked
// exactly in a PNG and put into a GIF palette. The stick figure's colours
// follow the study's figures loosely: measured markers in one colour, the
// inferred points (pelvis, head) and their bones in another, the bowl in a
// third, the solved skeleton in a fourth, on a grey floor.
#pragma once

#include <array>
#include <cstdint>

namespace motion::render {

struct Colour {
  uint8_t r = 0, g = 0, b = 0;

  double red() const { return r / 255.0; }
  double green() const { return g / 255.0; }
  double blue() const { return b / 255.0; }
  bool operator==(const Colour&) const = default;
};

namespace colours {
inline constexpr Colour kBackground{255, 255, 255};
inline constexpr Colour kFloor{228, 228, 228};
inline constexpr Colour kFloorGrid{200, 200, 200};
inline constexpr Colour kFloorEdge{150, 150, 150};
inline constexpr Colour kBone{64, 64, 64};
inline constexpr Colour kMeasured{31, 119, 180};   // measured markers (blue)
inline constexpr Colour kInferred{230, 85, 13};    // pelvis and head points, their bones (orange)
inline constexpr Colour kBowl{44, 160, 44};        // the bowl's ring (green)
inline constexpr Colour kSkeleton{148, 103, 189};  // the solved skeleton's bones and joints (purple)
inline constexpr Colour kText{33, 33, 33};

// Every colour the stick figure is drawn with (the GIF palette starts with these).
inline constexpr std::array<Colour, 10> kFigurePalette = {kBackground, kFloor,    kFloorGrid, kFloorEdge, kBone,
                                                          kMeasured,   kInferred, kBowl,      kSkeleton,  kText};

// Series colours of the plots (Tableau 10).
inline constexpr std::array<Colour, 10> kSeries = {
    Colour{31, 119, 180}, Colour{255, 127, 14},  Colour{44, 160, 44},   Colour{214, 39, 40},  Colour{148, 103, 189},
    Colour{140, 86, 75},  Colour{227, 119, 194}, Colour{127, 127, 127}, Colour{188, 189, 34}, Colour{23, 190, 207}};
}  // namespace colours

}  // namespace motion::render
