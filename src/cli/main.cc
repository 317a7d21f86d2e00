// The `adit` command line. Subcommands live in their own files (commands.h); this file
// only declares them to CLI11 so `--help` lists everything with its defaults.
#include <malloc.h>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

int main(int argc, char** argv) {
  // Every plan cycle allocates ~8 MB of fresh grids (terrain map, C-space layers). With
  // glibc's default thresholds they are mmap'd and returned to the OS each cycle, and a
  // quarter of the cycle went to page faults and zeroing (docs/notes-plan-speed.md). Keep
  // such blocks in the heap instead; no output changes, only where memory comes from.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  using namespace adit::cli;
  CLI::App app{"adit: autonomy and mapping core for robots that explore and map underground mines"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "adit 0.1 (frame log version 1)");

  ImportArgs import_args;
  CLI::App* import = app.add_subcommand("import", "import a CARMEN log (.clf, .log, .log.gz) or a ROS 1 bag (.bag) into a frame log");
  import->add_option("FILE", import_args.input, "the log to import")->required()->check(CLI::ExistingFile);
  import->add_option("--out", import_args.output, "the frame log to write")->required();
  import->add_option("--laser-topic", import_args.laser_topic, "bag only: the sensor_msgs/LaserScan topic (default: the first by name)");
  import->add_option("--odom-topic", import_args.odom_topic, "bag only: the nav_msgs/Odometry topic (default: the first by name)");

  CLI::App* log = app.add_subcommand("log", "inspect frame logs");
  log->require_subcommand(1);
  std::string log_path;
  CLI::App* check = log->add_subcommand("check", "validate a frame log; exit 0 only if it is whole and valid");
  check->add_option("LOG", log_path, "the frame log")->required();
  CLI::App* cat = log->add_subcommand("cat", "print a frame log as JSON, one line per frame (after a header line)");
  cat->add_option("LOG", log_path, "the frame log")->required();

  ReplayArgs replay_args;
  CLI::App* replay = app.add_subcommand("replay", "run a frame log through the core; writes DIR/trace.jsonl and DIR/summary.json");
  replay->add_option("LOG", replay_args.log, "the frame log")->required();
  replay->add_option("--out", replay_args.out_dir, "output folder (created)")->required();
  replay->add_option("--params", replay_args.params_path, "YAML file overriding the default parameters");
  replay->add_flag("--start", replay_args.start, "inject an operator start at the first frame's time (real logs have none)");
  replay->add_flag("--quiet", replay_args.quiet, "no progress on stderr");

  CLI::App* params = app.add_subcommand("params", "parameters");
  params->require_subcommand(1);
  std::string params_path;
  CLI::App* print = params->add_subcommand("print", "print the resolved parameter tree with units and reasons");
  print->add_option("--params", params_path, "YAML file overriding the defaults");
  bool print_map = false;
  print->add_flag("--map", print_map, "adit map's tree: the core's plus its scan_refinement group");

  OptimizeArgs optimize_args;
  CLI::App* optimize = app.add_subcommand("optimize", "optimise a 2-D pose graph (g2o or TORO); prints chi2, iterations and times as JSON");
  optimize->add_option("GRAPH", optimize_args.graph, "the pose graph")->required();
  optimize->add_option("--out", optimize_args.out, "write the optimised graph here (g2o)");
  optimize->add_option("--init", optimize_args.init, "initial guess: auto (the file's poses, chordal if it has none), file, chordal")->capture_default_str();
  optimize->add_option("--iterations-max", optimize_args.iterations_max, "bound on Levenberg-Marquardt iterations")->capture_default_str();
  optimize->add_flag("--sesync-check", optimize_args.sesync_check, "also refine SE-Sync's objective from the optimum and print it (sesync_objective_refined)");

  MapArgs map_args;
  CLI::App* map = app.add_subcommand("map", "2-D SLAM over a log (frame log, .bag or CARMEN): DIR/trajectory.tum, graph.g2o, map.pgm/.yaml/.png, summary.json");
  map->add_option("LOG", map_args.log, "the log")->required()->check(CLI::ExistingFile);
  map->add_option("--out", map_args.out_dir, "output folder (created)")->required();
  map->add_flag("--no-odometry", map_args.no_odometry, "ignore wheel odometry (laser only)");
  map->add_flag("--odometry-only", map_args.odometry_only, "write the raw odometry nearest each scan stamp instead of SLAM");
  map->add_flag("--no-loop-closure", map_args.no_loop_closure, "consecutive edges only");
  map->add_flag("--no-grid", map_args.no_grid, "do not render the occupancy grid");
  map->add_flag("--quiet", map_args.quiet, "no progress on stderr");
  map->add_option("--params", map_args.params_path, "YAML params file: the core's tree (its slam section is used) plus scan_refinement (adit params print --map)")->check(CLI::ExistingFile);
  CLI::Option* refine_on = map->add_flag("--refine-scans", map_args.refine_scans, "run the scan-level refinement even if the params file switches it off (it is on by default)");
  CLI::Option* refine_param = map->add_option("--refine-param", map_args.refine_params, "NAME=VALUE: a scan refinement parameter (e.g. match_every=3, matcher.iterations_max=20); implies --refine-scans");
  map->add_option("--laser-mount", map_args.laser_mount, "X,Y,YAW: the horizontal laser's pose on the base (m, m, rad), replacing the log's (for logs with a wrong tf)");
  map->add_flag("--no-refine-scans", map_args.no_refine_scans, "skip the scan-level refinement: Slam2d's own trajectory (the core's)")->excludes(refine_on)->excludes(refine_param);

  CLI::App* eval = app.add_subcommand("eval", "evaluate trajectories");
  eval->require_subcommand(1);
  EvalRelationsArgs eval_args;
  CLI::App* relations = eval->add_subcommand("relations", "Kuemmerle et al. 2009 relative error of a TUM trajectory against a relations file, as JSON");
  relations->add_option("TRAJECTORY", eval_args.trajectory, "TUM trajectory")->required()->check(CLI::ExistingFile);
  relations->add_option("RELATIONS", eval_args.relations, "relations file")->required()->check(CLI::ExistingFile);
  relations->add_option("--max-duration-s", eval_args.max_duration_s, "only relations with |t2 - t1| <= this (0: all)")->capture_default_str();
  EvalTrajectoryArgs trajectory_args;
  CLI::App* trajectory = eval->add_subcommand("trajectory", "absolute trajectory error (2-D; aligned by a rigid fit, anchored at the first pose, unaligned) of a TUM trajectory against a TUM ground truth, as JSON");
  trajectory->add_option("ESTIMATED", trajectory_args.estimated, "TUM trajectory")->required()->check(CLI::ExistingFile);
  trajectory->add_option("TRUTH", trajectory_args.truth, "TUM ground truth (e.g. adit run's truth.tum)")->required()->check(CLI::ExistingFile);
  trajectory->add_option("--stamp-tolerance-s", trajectory_args.stamp_tolerance_s, "pair each estimated pose with the truth pose nearest in time within this")->capture_default_str();

#ifdef ADIT_HAVE_RUN
  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "run a scenario closed loop (simulator + core); writes frames, trace, truth and summary into DIR");
  run->add_option("SCENARIO", run_args.scenario, "the scenario file (docs/scenarios.md)")->required();
  run->add_option("--seed", run_args.seed, "random seed (default: the scenario's)");
  run->add_option("--out", run_args.out_dir, "output folder (created)")->required();
  run->add_flag("--quiet", run_args.quiet, "no progress on stderr");

  CertifyArgs certify_args;
  CLI::App* certify = app.add_subcommand("certify", "run every scenario of a catalogue over N seeds; writes DIR/report.md and DIR/report.json by requirement");
  certify->add_option("CATALOGUE", certify_args.catalogue, "folder of scenario files")->required();
  certify->add_option("--seeds", certify_args.seeds, "seeds 1..N per scenario")->capture_default_str()->check(CLI::Range(1, 1000));
  certify->add_option("--out", certify_args.out_dir, "output folder (created)")->required();
  certify->add_option("--requirements", certify_args.requirements, "the numbered requirements (REQ-n: statement)")->capture_default_str();
  certify->add_option("--jobs", certify_args.jobs, "runs at once, one thread each (the report does not depend on it)")->capture_default_str()->check(CLI::Range(1, 64));
  certify->add_flag("--frames", certify_args.frames, "keep each run's frame log frames.adit (mathies: ~300 MB a seed; the reproduce line remakes it exactly)");
  certify->add_flag("--quiet", certify_args.quiet, "no progress on stderr");
#endif

#ifdef ADIT_HAVE_RENDER
  RenderArgs render_args;
  CLI::App* render = app.add_subcommand("render", "draw a PLY cloud or mesh (OSMesa 3-D view, depth-shaded) or a PGM map (CPU raster) to a PNG; or a folder's report.md");
  render->add_option("INPUT", render_args.input, "a .ply (cloud or mesh), a P5 .pgm map, or with --report a run's or map's folder")->required()->check(CLI::ExistingPath);
  render->add_option("--out", render_args.out, "the PNG to write");
  render->add_flag("--report", render_args.report, "INPUT is a folder: write INPUT/report.md from its trace, trajectory, map and PLY files");
  render->add_option("--camera", render_args.camera, "3-D camera from the model's box: iso, top, side, along")->capture_default_str();
  render->add_option("--width", render_args.width_px, "picture width in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  render->add_option("--height", render_args.height_px, "picture height in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  render->add_option("--eye", render_args.eye, "explicit camera position X,Y,Z (with --target; overrides --camera)");
  render->add_option("--target", render_args.target, "explicit camera target X,Y,Z (with --eye)");
  render->add_option("--up", render_args.up, "explicit camera up vector X,Y,Z")->capture_default_str();
  render->add_option("--fov", render_args.fov_deg, "explicit camera vertical field of view, degrees")->capture_default_str();
  render->add_option("--point-size", render_args.point_size_px, "point size in pixels (clouds)")->capture_default_str();
  render->add_option("--scale", render_args.scale, "PGM maps: pixels per cell")->capture_default_str()->check(CLI::Range(1, 64));
  render->add_flag("--quiet", render_args.quiet, "no progress on stderr");
#endif

  CLI11_PARSE(app, argc, argv);

  if (*import) return RunImport(import_args);
  if (*check) return RunLogCheck(log_path);
  if (*cat) return RunLogCat(log_path);
  if (*replay) return RunReplay(replay_args);
  if (*print) return RunParamsPrint(params_path, print_map);
  if (*optimize) return RunOptimize(optimize_args);
#ifdef ADIT_HAVE_RUN
  if (*run) return RunRun(run_args);
  if (*certify) return RunCertify(certify_args);
#endif
  if (*map) return RunMap(map_args);
#ifdef ADIT_HAVE_RENDER
  if (*render) return RunRender(render_args);
#endif
  if (*relations) return RunEvalRelations(eval_args);
  if (*trajectory) return RunEvalTrajectory(trajectory_args);
  return 2;
}
