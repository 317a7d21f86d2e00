// Makes fixtures/worlds/bruceton.png, the cleaned floor plan of the NIOSH Pittsburgh
// (Bruceton) research mines, from the DARPA SubT tunnel-circuit map (tunnel_map.png).
// Usage: adit_sim_bruceton_raster SOURCE.png OUT.png   (prints the measurements)
//
// Steps (fixtures/worlds/bruceton.md has the why and the figures):
//   1. dark = opaque pixels with max(R, G, B) <= 100: the black drift lines, decision
//      points, outlines and dashes; blue labels and the grey old workings drop out;
//   2. blank the title block and the legend (their black text is not mine);
//   3. measure the 25 m scale bar: the median length of the dark runs of its rows;
//   4. (a) each decision point (a black disk of ~33 px) is drawn with a white ring of
//      ~6 px that cuts the drift lines; the disk is the only shape in which a circle of
//      radius > 13 px fits, so those cores are found by erosion and grown by 22 px to a
//      disk of ~3.5 m radius that covers the ring; (b) opening with a disk of radius 7 px
//      then removes the thin mine outlines (<= 5 px) and keeps the drift lines (~25 px);
//   5. keep the 4-connected components of at least a tenth of the largest: the two
//      networks all vehicles could reach, the Safety Research (SR) and Experimental (EX)
//      courses, which are not connected to each other; this drops the dashed boundary
//      lines and stray text;
//   6. add the scale bar back as a separate free pocket, so the raster carries its scale;
//   7. resample to 0.25 m/px: an output pixel is free if >= 8 of 16 samples are free;
//   8. crop to the free pixels plus a 4 px rock margin and write a 1-bit PNG (white free).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "sim/png_image.h"

namespace {

using adit::sim::Image;

constexpr double kBarMetres = 25.0;
constexpr double kOutResolution = 0.25;  // m/px
constexpr int kOpenRadiusPx = 7, kCoreRadiusPx = 13, kRingFillPx = 22, kMarginPx = 4;
struct Rect { int x0, y0, x1, y1; };  // [x0, x1) x [y0, y1), source pixels
constexpr Rect kTitle{0, 0, 1700, 1500};
constexpr Rect kLegend{3700, 1750, 4677, 2500};
constexpr Rect kBarSearch{3700, 2250, 4677, 2500};

struct Mask {
  int w = 0, h = 0;
  std::vector<std::uint8_t> v;
  std::uint8_t& At(int x, int y) { return v[static_cast<std::size_t>(y) * w + x]; }
  std::uint8_t At(int x, int y) const { return v[static_cast<std::size_t>(y) * w + x]; }
};

bool Inside(const Rect& r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

// Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions" (2012), 1-D pass.
void Edt1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s;
    for (;;) {
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) { v[0] = q; z[0] = -std::numeric_limits<double>::infinity(); k = 0; }
    else { ++k; v[k] = q; z[k] = s; }
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

// Squared Euclidean distance from every pixel to the nearest pixel with mask == value.
std::vector<double> SquaredDistanceTo(const Mask& m, std::uint8_t value) {
  const double inf = 1e20;
  std::vector<double> dist(m.v.size());
  for (std::size_t i = 0; i < m.v.size(); ++i) dist[i] = m.v[i] == value ? 0.0 : inf;
  const int n = std::max(m.w, m.h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < m.w; ++x) {
    f.resize(m.h); d.resize(m.h);
    for (int y = 0; y < m.h; ++y) f[y] = dist[static_cast<std::size_t>(y) * m.w + x];
    Edt1d(f, d, v, z);
    for (int y = 0; y < m.h; ++y) dist[static_cast<std::size_t>(y) * m.w + x] = d[y];
  }
  for (int y = 0; y < m.h; ++y) {
    f.resize(m.w); d.resize(m.w);
    for (int x = 0; x < m.w; ++x) f[x] = dist[static_cast<std::size_t>(y) * m.w + x];
    Edt1d(f, d, v, z);
    for (int x = 0; x < m.w; ++x) dist[static_cast<std::size_t>(y) * m.w + x] = d[x];
  }
  return dist;
}

Mask Erode(const Mask& m, int r) {  // keep pixels farther than r from the background
  const std::vector<double> d = SquaredDistanceTo(m, 0);
  Mask out = m;
  for (std::size_t i = 0; i < d.size(); ++i) out.v[i] = d[i] > double(r) * r ? 1 : 0;
  return out;
}

Mask Dilate(const Mask& m, int r) {  // add pixels within r of the foreground
  const std::vector<double> d = SquaredDistanceTo(m, 1);
  Mask out = m;
  for (std::size_t i = 0; i < d.size(); ++i) out.v[i] = d[i] <= double(r) * r ? 1 : 0;
  return out;
}

// Step 5: the large 4-connected components (explicit stack, bounded by the pixel count).
Mask LargeComponents(const Mask& m) {
  std::vector<int> label(m.v.size(), 0);
  std::vector<std::size_t> sizes{0}, stack;
  std::vector<Rect> boxes{Rect{0, 0, 0, 0}};
  for (std::size_t seed = 0; seed < m.v.size(); ++seed) {
    if (!m.v[seed] || label[seed]) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    boxes.push_back(Rect{m.w, m.h, 0, 0});
    stack.push_back(seed);
    label[seed] = id;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      ++sizes[id];
      const int x = static_cast<int>(p % m.w), y = static_cast<int>(p / m.w);
      Rect& b = boxes[id];
      b = Rect{std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x + 1), std::max(b.y1, y + 1)};
      const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= m.w || ny[k] >= m.h) continue;
        const std::size_t q = static_cast<std::size_t>(ny[k]) * m.w + nx[k];
        if (m.v[q] && !label[q]) { label[q] = id; stack.push_back(q); }
      }
    }
  }
  const std::size_t largest = *std::max_element(sizes.begin(), sizes.end());
  std::vector<std::uint8_t> kept(sizes.size(), 0);
  std::printf("components (* kept: >= 10 %% of the largest):\n");
  for (std::size_t id = 1; id < sizes.size(); ++id) {
    kept[id] = sizes[id] * 10 >= largest ? 1 : 0;
    const Rect& b = boxes[id];
    std::printf("  %c %8zu px, cols %d..%d, rows %d..%d\n", kept[id] ? '*' : ' ', sizes[id], b.x0, b.x1 - 1, b.y0, b.y1 - 1);
  }
  Mask out = m;
  for (std::size_t i = 0; i < m.v.size(); ++i) out.v[i] = kept[label[i]];
  return out;
}

// Step 3: the bar's rows are the rows of the search box with a dark run >= 100 px.
Rect MeasureBar(const Mask& dark, double* bar_px) {
  std::vector<int> runs;
  Rect bar{kBarSearch.x1, kBarSearch.y1, kBarSearch.x0, kBarSearch.y0};
  for (int y = kBarSearch.y0; y < kBarSearch.y1; ++y) {
    int best = 0, best_x0 = 0;
    for (int x = kBarSearch.x0; x < kBarSearch.x1;) {
      if (!dark.At(x, y)) { ++x; continue; }
      const int x0 = x;
      while (x < kBarSearch.x1 && dark.At(x, y)) ++x;
      if (x - x0 > best) { best = x - x0; best_x0 = x0; }
    }
    if (best < 100) continue;
    runs.push_back(best);
    bar = Rect{std::min(bar.x0, best_x0), std::min(bar.y0, y), std::max(bar.x1, best_x0 + best), std::max(bar.y1, y + 1)};
  }
  std::sort(runs.begin(), runs.end());
  *bar_px = runs.empty() ? 0.0 : runs[runs.size() / 2];
  return bar;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE.png OUT.png\n", argv[0]);
    return 2;
  }
  auto source = adit::sim::ReadPng(argv[1], 4);
  if (!source.ok()) { std::fprintf(stderr, "%s\n", source.error().message.c_str()); return 1; }
  const Image& img = source.value();
  Mask dark{img.width, img.height, std::vector<std::uint8_t>(static_cast<std::size_t>(img.width) * img.height)};
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {  // step 1
      const int m = std::max({img.At(x, y, 0), img.At(x, y, 1), img.At(x, y, 2)});
      dark.At(x, y) = img.At(x, y, 3) >= 128 && m <= 100 ? 1 : 0;
    }
  }
  double bar_px = 0.0;
  const Rect bar = MeasureBar(dark, &bar_px);
  if (bar_px <= 0) { std::fprintf(stderr, "%s: scale bar not found\n", argv[1]); return 1; }
  const double src_res = kBarMetres / bar_px;
  std::printf("source: %d x %d px\nscale bar: %.0f px (rows %d..%d, cols %d..%d) = 25 m -> %.6f m/px\n",
              img.width, img.height, bar_px, bar.y0, bar.y1 - 1, bar.x0, bar.x1 - 1, src_res);
  Mask net = dark;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (Inside(kTitle, x, y) || Inside(kLegend, x, y)) net.At(x, y) = 0;  // step 2
  // Step 4a: decision points are the only places a disk of radius > 13 px fits in the dark
  // set (lines are ~25 px wide, points ~33 px); grow their cores over the white rings.
  const Mask rings = Dilate(Erode(net, kCoreRadiusPx), kRingFillPx);
  for (std::size_t i = 0; i < net.v.size(); ++i) net.v[i] |= rings.v[i];
  net = Dilate(Erode(net, kOpenRadiusPx), kOpenRadiusPx);  // step 4b: opening
  net = LargeComponents(net);                                       // step 5
  for (int y = bar.y0; y < bar.y1; ++y)
    for (int x = bar.x0; x < bar.x1; ++x) net.At(x, y) = dark.At(x, y);  // step 6
  // Step 7: resample.
  const double s = kOutResolution / src_res;  // source pixels per output pixel
  const int ow = static_cast<int>(img.width / s), oh = static_cast<int>(img.height / s);
  Mask out{ow, oh, std::vector<std::uint8_t>(static_cast<std::size_t>(ow) * oh)};
  int x_min = ow, y_min = oh, x_max = -1, y_max = -1;
  for (int y = 0; y < oh; ++y) {
    for (int x = 0; x < ow; ++x) {
      int n = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const int sx = std::min(img.width - 1, static_cast<int>((x + (i + 0.5) / 4.0) * s));
          const int sy = std::min(img.height - 1, static_cast<int>((y + (j + 0.5) / 4.0) * s));
          n += net.At(sx, sy);
        }
      out.At(x, y) = n >= 8 ? 1 : 0;
      if (out.At(x, y)) { x_min = std::min(x_min, x); y_min = std::min(y_min, y); x_max = std::max(x_max, x); y_max = std::max(y_max, y); }
    }
  }
  // Step 8: crop and write.
  const int cx0 = x_min - kMarginPx, cy0 = y_min - kMarginPx;
  Image result;
  result.width = x_max - x_min + 1 + 2 * kMarginPx;
  result.height = y_max - y_min + 1 + 2 * kMarginPx;
  result.channels = 1;
  result.pixels.assign(static_cast<std::size_t>(result.width) * result.height, 0);
  for (int y = 0; y < result.height; ++y)
    for (int x = 0; x < result.width; ++x) {
      const int ox = x + cx0, oy = y + cy0;
      if (ox >= 0 && oy >= 0 && ox < ow && oy < oh && out.At(ox, oy)) result.pixels[static_cast<std::size_t>(y) * result.width + x] = 255;
    }
  std::printf("output: %d x %d px at %.2f m/px (%.1f x %.1f m), crop origin (%d, %d) in the %.2f m/px frame\n",
              result.width, result.height, kOutResolution, result.width * kOutResolution,
              result.height * kOutResolution, cx0, cy0, kOutResolution);
  std::printf("scale bar in output: cols %.1f..%.1f, rows %.1f..%.1f\n", bar.x0 / s - cx0, bar.x1 / s - cx0,
              bar.y0 / s - cy0, bar.y1 / s - cy0);
  if (auto st = adit::sim::WritePngGrey(argv[2], result, 1)) { std::fprintf(stderr, "%s\n", st->message.c_str()); return 1; }
  return 0;
}
