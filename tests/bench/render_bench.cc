// 3-D views with OSMesa (issue 6 figure: 1 M points at 1920 x 1080 in <= 2 s), and the
// parts of one view: the context, the CPU colouring, the draw. The models are synthetic and
// deterministic: a 100 m drift of 5 m x 3 m cross-section on a 5 % grade with a side drift
// (points on its surface), and the same drift as a tube mesh of 0.25 m sections.
// Run: build-render/render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <string_view>

#include "render/sha256.h"
#include "render/view_render.h"

namespace adit::render {
namespace {

// Golden-ratio sequences: evenly spread, no random generator needed.
Points3f Drift(std::int64_t n) {
  Points3f points;
  points.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const double s = std::fmod(i * 0.6180339887, 1.0), u = std::fmod(i * 0.7548776662, 1.0);
    const double a = 2.0 * M_PI * u;
    if (i % 5 == 0) {  // the side drift, along y at x = 50 m
      points.emplace_back(static_cast<float>(50.0 + 2.0 * std::cos(a)), static_cast<float>(2.0 + 30.0 * s),
                          static_cast<float>(1.5 + 1.5 * std::sin(a) + 2.5));
    } else {
      const double x = 100.0 * s;
      points.emplace_back(static_cast<float>(x), static_cast<float>(2.5 * std::cos(a)),
                          static_cast<float>(1.5 + 1.5 * std::sin(a) + 0.05 * x));
    }
  }
  return points;
}

TriangleMesh Tube(int sections, int around) {
  TriangleMesh mesh;
  for (int s = 0; s < sections; ++s) {
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * M_PI * k / around, x = 0.25 * s;
      mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(2.5 * std::cos(a)),
                                 static_cast<float>(1.5 + 1.5 * std::sin(a) + 0.05 * x));
    }
  }
  for (int s = 0; s + 1 < sections; ++s) {
    for (int k = 0; k < around; ++k) {
      const std::uint32_t a = s * around + k, b = s * around + (k + 1) % around;
      mesh.triangles.push_back({a, b, b + around});
      mesh.triangles.push_back({a, b + around, a + around});
    }
  }
  return mesh;
}

void BM_CloudView(benchmark::State& state) {
  const Points3f points = Drift(state.range(0));
  ViewParams params;
  params.width_px = 1920;
  params.height_px = 1080;
  for (auto _ : state) {
    Outcome<View> view = RenderCloudView(points, params);
    if (!view.ok()) state.SkipWithError(view.error().message.c_str());
    benchmark::DoNotOptimize(view);
  }
  state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_CloudView)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MeshView(benchmark::State& state) {
  const TriangleMesh mesh = Tube(static_cast<int>(state.range(0)), 64);
  ViewParams params;
  params.width_px = 1920;
  params.height_px = 1080;
  for (auto _ : state) {
    Outcome<View> view = RenderMeshView(mesh, params);
    if (!view.ok()) state.SkipWithError(view.error().message.c_str());
    benchmark::DoNotOptimize(view);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_MeshView)->Arg(400)->Arg(8000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The parts of a cloud view at 1 M points.
void BM_CloudColours(benchmark::State& state) {
  const Points3f points = Drift(1000000);
  const Bounds bounds = CloudBounds(points, "bench").value();
  const Camera camera = NamedCamera("iso", bounds, 16.0f / 9.0f).value();
  for (auto _ : state) benchmark::DoNotOptimize(CloudColours(points, bounds, camera));
}
BENCHMARK(BM_CloudColours)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ContextCreate(benchmark::State& state) {
  for (auto _ : state) {
    Outcome<std::unique_ptr<OsmesaContext>> context = OsmesaContext::Create(1920, 1080);
    benchmark::DoNotOptimize(context);
  }
}
BENCHMARK(BM_ContextCreate)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace adit::render

// The report's product hash (render/sha256.h): 64 MiB in 1 MiB pieces, as it reads a frame
// log; bytes/s is the figure (the mathies frame log is 292 MB).
void BM_Sha256(benchmark::State& state) {
  std::string data(64u << 20, '\0');
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<char>((i * 2654435761u) >> 13);
  for (auto _ : state) {
    adit::render::Sha256 sha;
    for (std::size_t i = 0; i < data.size(); i += 1u << 20) sha.Update(std::string_view(data).substr(i, 1u << 20));
    benchmark::DoNotOptimize(sha.HexDigest());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(data.size()));
}
BENCHMARK(BM_Sha256)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
