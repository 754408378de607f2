#include "hexflow/graph/pipeline.h"

#include <oneapi/tbb/flow_graph.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <unistd.h>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/interrupt.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/resources.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/graph/frames_stage.h"
#include "hexflow/graph/size_field.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::graph {

const char* stage_name(Stage s) {
  static constexpr std::array<const char*, kNumStages> names = {
      "tet_input", "boundary", "frame_field", "curl_correction", "pgp",   "pointset",
      "refinement", "tprime",  "matching",    "selection",       "assembly", "output", "check"};
  return names[static_cast<std::size_t>(s)];
}

namespace {
constexpr std::size_t kPeakBase = std::size_t{128} << 20, kPeakPerTet = 1024;
}  // namespace

std::size_t estimated_peak_bytes(std::size_t tets) { return kPeakBase + kPeakPerTet * tets; }

namespace {

namespace flow = oneapi::tbb::flow;

// A size as people write it (std::to_string gives 0.000000 for 1e-7 and 300 digits for 1e300).
std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string mib(std::size_t bytes) {
  if (bytes < (std::size_t{1} << 20)) return std::to_string((bytes + 512) >> 10) + " KiB";  // --max-memory 1K
  return std::to_string((bytes + (std::size_t{1} << 19)) >> 20) + " MiB";
}
using clock = std::chrono::steady_clock;

// Messages: each names the data a stage produced; the data itself lives in the Run, where
// every node writes only its own part.
struct InputMsg {};
struct BoundaryMsg {};
struct FramesMsg {};
struct ParamMsg {};
struct PointsMsg {};
struct BorderMsg {};
struct TPrimeMsg {};
struct CandidatesMsg {};
struct SelectionMsg {};
struct MeshMsg {};
struct WrittenMsg {};
struct CheckedMsg {};

struct Run {
  const PipelineOptions& opt;
  PipelineResult& out;
  TetAdjacency adjacency;                     // of T
  BoundarySurface boundary;                   // dT
  std::unique_ptr<ParamSupport> support;      // edges, triangles, transport
  TetAdjacency tprime_adjacency;
  kernels::CandidateList candidates;
  std::vector<std::uint8_t> selected;
  std::unique_ptr<kernels::RemeshSupport> remesh_support;  // of dT, built beside FF and PGP
  std::atomic<int> failed_stage{-1};
  // The stages run on the input moved by -origin (engine/geometry.h local_origin); files and the
  // result are in the file's frame.
  Vec3 origin = Vec3::Zero();

  // A copy of `mesh` (anything with `points`) in the file's frame.
  template <class M>
  M in_file_frame(M mesh) const {
    translate(mesh.points, origin);
    return mesh;
  }

  kernels::FrameInput frames() const { return {out.field.rotation, out.field.size}; }

  // Runs f as stage s: reports begin and end, records its wall time.
  template <class F>
  void timed(Stage s, F&& f) {
    if (opt.on_stage) opt.on_stage(s, -1);
    const auto t0 = clock::now();
    try {
      f();
    } catch (...) {
      int none = -1;
      failed_stage.compare_exchange_strong(none, static_cast<int>(s));  // the first failure names the stage
      throw;
    }
    const double sec = std::chrono::duration<double>(clock::now() - t0).count();
    out.seconds[static_cast<std::size_t>(s)] = sec;
    if (opt.max_memory_bytes > 0) {
      const std::size_t rss = current_rss_bytes();
      if (rss > opt.max_memory_bytes) {
        int none = -1;
        failed_stage.compare_exchange_strong(none, static_cast<int>(s));
        throw ResourceError("after the " + std::string(stage_name(s)) + " stage the run uses " + mib(rss) +
                            ", above --max-memory " + mib(opt.max_memory_bytes) + ": stopped");
      }
    }
    if (opt.on_stage) opt.on_stage(s, sec);
  }

  std::filesystem::path dump(const char* name) const { return opt.dump_dir / name; }
  bool dumping() const { return !opt.dump_dir.empty(); }
};

// Renames the written file to the output if the check passed; otherwise keeps it in the dump
// folder (or removes it) and fails loudly.
void publish_checked_output(const std::filesystem::path& unchecked, const std::filesystem::path& input,
                            const PipelineOptions& options, const kernels::MeshCheckResult& check) {
  std::error_code ec;
  if (check.ok()) {
    if (!options.force && std::filesystem::exists(options.output)) {
      std::filesystem::remove(unchecked, ec);
      throw OutputError(options.output.string() + ": exists (appeared during the run); use --force to overwrite");
    }
    std::filesystem::rename(unchecked, options.output, ec);
    if (ec) throw OutputError(options.output.string() + ": cannot write (" + ec.message() + ")");
    return;
  }
  std::string kept = "not written";
  if (!options.dump_dir.empty()) {
    const auto dest = options.dump_dir / ("unchecked_output" + options.output.extension().string());
    std::filesystem::rename(unchecked, dest, ec);
    if (!ec) kept = "kept as " + dest.string();
  }
  if (ec || options.dump_dir.empty()) std::filesystem::remove(unchecked, ec);
  throw GeometryError(input.string() + ": check: the output mesh fails its check (" + kept + "): " + check.summary());
}

}  // namespace

PipelineResult run_pipeline(const std::filesystem::path& input, const PipelineOptions& options) {
  PipelineResult out;
  Run run{options, out, {}, {}, {}, {}, {}, {}, {}};  // failed_stage keeps its -1
  if (run.dumping()) {
    std::error_code ec;
    std::filesystem::create_directories(options.dump_dir, ec);
    if (ec) throw OutputError(options.dump_dir.string() + ": cannot create the dump folder (" + ec.message() + ")");
    for (const char* f : {"frames.vtu", "points.xyz", "border.obj", "tprime.mesh"})
      io::check_writable(run.dump(f), options.force);
  }
  const auto t0 = clock::now();
  flow::graph g;
  auto serial = flow::serial;

  flow::function_node<flow::continue_msg, InputMsg> tet_input(g, serial, [&](flow::continue_msg) {
    run.timed(Stage::TetInput, [&] {
      TetInputOptions in = options.input;
      in.renumber = true;  // nothing the pipeline writes names an input vertex or tet
      // A surface tetrahedralized at the hex size asked for, where its own default is coarser
      // (on tets several times the hex size, PGP cannot carry the periods: 2% hexes).
      if (in.surface_max_default_edge <= 0 && options.size > 0) in.surface_max_default_edge = options.size;
      if (!options.size_field.empty()) in.surface_default_size_tets = 0;  // the field gives the sizes
      // A surface's tets within --max-memory, refused before TetGen builds them (a fine --size
      // on a coarse part: 9 M tets took 50 s and 1.7 GB before the check after the stage).
      if (options.max_memory_bytes > 0) {
        // estimated_peak_bytes inverted (below its base, no tet fits: a budget under one)
        in.surface_max_tets = options.max_memory_bytes > kPeakBase
                                  ? static_cast<double>((options.max_memory_bytes - kPeakBase) / kPeakPerTet)
                                  : 0.5;
      }
      try {
        out.input = load_tet_input(input, in);
      } catch (const ResourceError& e) {
        throw ResourceError(std::string(e.what()) + " tets that --max-memory " + mib(options.max_memory_bytes) +
                            " allows: stopped before TetGen");
      }
      if (options.max_memory_bytes > 0) {
        const std::size_t need = estimated_peak_bytes(out.input.mesh.tets.size());
        if (need > options.max_memory_bytes)
          throw ResourceError(input.string() + ": " + std::to_string(out.input.mesh.tets.size()) +
                              " tets need about " + mib(need) + ", above --max-memory " +
                              mib(options.max_memory_bytes) + ": stopped before the heavy stages");
      }
      // A size far below the part's (--size 1e-300) would make the refinement's samples and T'
      // explode: refused here, as tetrahedralize refuses such a target for a surface.
      if (options.size > 0) {
        const double tets = total_volume(out.input.mesh) / (std::pow(options.size, 3) / (6 * std::sqrt(2.0)));
        if (!(tets <= 4e8))
          throw GeometryError(input.string() + ": a size of " + number(options.size) + " would make about " +
                              number(tets) + " tets (more than 400 million): choose a larger size");
      }
      run.adjacency = std::move(out.input.adjacency);  // built by the validation
      run.origin = local_origin(out.input.mesh.points);
      translate(out.input.mesh.points, -run.origin);
    });
    return InputMsg{};
  });
  flow::function_node<InputMsg, BoundaryMsg> boundary(g, serial, [&](InputMsg) {
    run.timed(Stage::Boundary, [&] {
      run.boundary = extract_boundary(out.input.mesh, run.adjacency);
      out.boundary_triangles = run.boundary.surface.tris.size();
      // The refinement's closest-point tree and inside test of dT, while the frame field and
      // PGP solve.
      run.remesh_support = std::make_unique<kernels::RemeshSupport>(run.boundary.surface);
    });
    return BoundaryMsg{};
  });
  flow::function_node<InputMsg, FramesMsg> frames(g, serial, [&](InputMsg) {
    run.timed(Stage::FrameField, [&] {
      kernels::FrameFieldParams p;
      p.size = options.size > 0 ? options.size : out.input.default_size.size;  // 0: the mean edge of T
      if (!options.size_field.empty()) p.vertex_size = evaluate_size_field(options.size_field, out.input.mesh, out.input.file_vertex);
      out.field = kernels::compute_frame_field(out.input.mesh, run.adjacency, p);
      double sum = 0;
      for (double h : out.field.size) sum += h;
      out.target_size = sum / static_cast<double>(std::max<std::size_t>(1, out.field.size.size()));
      if (run.dumping())
        io::write_vtu(run.dump("frames.vtu"), run.in_file_frame(to_hexdom(out.input.mesh)), io::WriteOptions{options.force},
                      frame_field_vtu(out.field, out.input.mesh.tets.size()));
    });
    return FramesMsg{};
  });
  flow::function_node<FramesMsg, ParamMsg> curl(g, serial, [&](FramesMsg) {
    run.timed(Stage::CurlCorrection, [&] {
      run.support = std::make_unique<ParamSupport>(prepare_param_support(out.input.mesh, run.adjacency, run.frames()));
      out.input_avg_edge = run.support->mean_edge;  // for the report: the same value, no second pass
      run_curl_step(*run.support, run.frames(), options.pointset, out.pointset);
    });
    return ParamMsg{};
  });
  flow::function_node<ParamMsg, ParamMsg> pgp(g, serial, [&](ParamMsg) {
    run.timed(Stage::Pgp, [&] { run_pgp_step(*run.support, run.frames(), options.pointset, out.pointset); });
    return ParamMsg{};
  });
  flow::function_node<ParamMsg, PointsMsg> pointset(g, serial, [&](ParamMsg) {
    run.timed(Stage::PointSet, [&] {
      run_extraction_step(*run.support, options.pointset, out.pointset);
      run.support.reset();  // edges, triangles and transport are not needed any more
      if (run.dumping()) write_point_set(run.dump("points.xyz"), run.in_file_frame(out.pointset.points), options.force);
    });
    return PointsMsg{};
  });
  flow::join_node<std::tuple<PointsMsg, BoundaryMsg>, flow::queueing> join(g);
  flow::function_node<std::tuple<PointsMsg, BoundaryMsg>, BorderMsg> refinement(
      g, serial, [&](const std::tuple<PointsMsg, BoundaryMsg>&) {
        run.timed(Stage::Refinement, [&] {
          const auto& p = out.pointset.points;
          if (p.points.empty())
            throw GeometryError(input.string() + ": the parameterization gave no points at size " +
                                number(out.target_size) + " (average input edge " +
                                number(average_edge_length(out.input.mesh)) +
                                "): the size is either larger than the part or far below the input's edges");
          std::vector<std::uint8_t> on(p.points.size());
          for (std::size_t k = 0; k < on.size(); ++k) on[k] = (p.flags[k] & kernels::kPointOnBoundary) ? 1 : 0;
          kernels::RemeshParams rp;
          rp.h = out.target_size;
          rp.epsilon = options.epsilon;
          out.remesh = kernels::remesh_boundary({run.boundary.surface, p.points, on, run.remesh_support.get()}, rp);
          run.remesh_support.reset();
          if (run.dumping()) io::write_obj(run.dump("border.obj"), run.in_file_frame(out.remesh.border), io::WriteOptions{options.force});
        });
        return BorderMsg{};
      });
  flow::function_node<BorderMsg, TPrimeMsg> tprime(g, serial, [&](BorderMsg) {
    run.timed(Stage::TPrime, [&] {
      kernels::TPrimeParams tp;
      tp.h = out.target_size;
      out.tprime = kernels::constrained_delaunay(out.remesh.border.points, out.remesh.border.tris, tp);
      // TetGen numbers T' in its insertion order: along a Morton curve the matching's, the
      // selection's and the check's neighbour reads hit the cache (the output's vertices are
      // T''s, so it comes out so numbered too).
      MortonRenumbering r = renumber_along_morton(out.tprime.mesh);
      out.tprime.mesh = std::move(r.mesh);
      std::vector<index_t> source(r.old_vertex.size());
      for (std::size_t v = 0; v < source.size(); ++v) source[v] = out.tprime.source_point[r.old_vertex[v]];
      out.tprime.source_point = std::move(source);
      if (run.dumping()) io::write_medit(run.dump("tprime.mesh"), run.in_file_frame(to_hexdom(out.tprime.mesh)), io::WriteOptions{options.force});
    });
    return TPrimeMsg{};
  });
  flow::function_node<TPrimeMsg, CandidatesMsg> matching(g, serial, [&](TPrimeMsg) {
    run.timed(Stage::Matching, [&] {
      run.tprime_adjacency = build_tet_adjacency(out.tprime.mesh);
      run.candidates = kernels::match_candidates(out.tprime.mesh, run.tprime_adjacency, options.recombine);
      out.candidates = run.candidates.size();
    });
    return CandidatesMsg{};
  });
  flow::function_node<CandidatesMsg, SelectionMsg> selection(g, serial, [&](CandidatesMsg) {
    run.timed(Stage::Selection, [&] {
      // T' is numbered along the Morton curve (above): the vertex numbers are the lanes' ranks.
      run.selected = kernels::select_parallel(out.tprime.mesh.num_vertices(), run.candidates);
      out.selected = 0;
      for (auto s : run.selected) out.selected += s;
    });
    return SelectionMsg{};
  });
  flow::function_node<SelectionMsg, MeshMsg> assembly(g, serial, [&](SelectionMsg) {
    run.timed(Stage::Assembly, [&] {
      out.recombined = kernels::assemble_hexdom(out.tprime.mesh, run.candidates, run.selected);
      for (const auto& t : kernels::templates(CellType::Hex)) out.hex_template_names.push_back(t.name);
    });
    return MeshMsg{};
  });
  // The file goes to a temporary name beside the target while the check runs; it becomes the
  // output only once the check passed (below, after the graph).
  const std::filesystem::path unchecked =
      options.output.empty() ? std::filesystem::path()
                             : options.output.parent_path() / ("." + options.output.stem().string() + ".unchecked-" +
                                                              std::to_string(::getpid()) +
                                                              options.output.extension().string());
  const InterruptCleanup unchecked_on_interrupt = unchecked.empty() ? InterruptCleanup() : InterruptCleanup(unchecked);
  flow::function_node<MeshMsg, WrittenMsg> output(g, serial, [&](MeshMsg) {
    run.timed(Stage::Output, [&] {
      if (!unchecked.empty()) {
        if (run.origin == Vec3::Zero()) io::write_volume(unchecked, out.recombined.mesh, io::WriteOptions{true});
        else io::write_volume(unchecked, run.in_file_frame(out.recombined.mesh), io::WriteOptions{true});
      }
    });
    return WrittenMsg{};
  });
  flow::function_node<MeshMsg, CheckedMsg> check(g, serial, [&](MeshMsg) {
    run.timed(Stage::Check, [&] {
      out.tprime_volume = total_volume(out.tprime.mesh);
      kernels::MeshCheckParams cp;
      cp.reference_volume = out.tprime_volume;
      cp.volume_tolerance = options.check_volume_tolerance;
      cp.reference_tets = &out.tprime.mesh;  // the exact test: the cells regroup T's tets
      // The cells' boundary is the remeshed border (any Steiner point of T' lies on it).
      cp.boundary = kernels::MeshCheckParams::BoundaryDistance{out.remesh.after.dist1, out.remesh.after.dist2,
                                                               out.remesh.epsilon};
      cp.input_volume = total_volume(out.input.mesh);
      cp.input_volume_tolerance = options.check_input_volume_tolerance;
      out.check = kernels::check_hexdom(out.recombined.mesh, cp);
    });
    return CheckedMsg{};
  });
  flow::join_node<std::tuple<WrittenMsg, CheckedMsg>, flow::queueing> finished(g);

  flow::make_edge(tet_input, boundary);
  flow::make_edge(tet_input, frames);
  flow::make_edge(frames, curl);
  flow::make_edge(curl, pgp);
  flow::make_edge(pgp, pointset);
  flow::make_edge(pointset, flow::input_port<0>(join));
  flow::make_edge(boundary, flow::input_port<1>(join));
  flow::make_edge(join, refinement);
  flow::make_edge(refinement, tprime);
  flow::make_edge(tprime, matching);
  flow::make_edge(matching, selection);
  flow::make_edge(selection, assembly);
  flow::make_edge(assembly, output);
  flow::make_edge(assembly, check);
  flow::make_edge(output, flow::input_port<0>(finished));
  flow::make_edge(check, flow::input_port<1>(finished));

  tet_input.try_put(flow::continue_msg{});
  try {
    g.wait_for_all();  // rethrows the first exception of a node
  } catch (const GeometryError& e) {
    std::error_code ignored;
    if (!unchecked.empty()) std::filesystem::remove(unchecked, ignored);
    // Geometry errors of the later stages come from the kernels, which know no file: name it.
    const std::string what = e.what();
    const int s = run.failed_stage.load();
    if (what.starts_with(input.string()) || s < 0) throw;
    throw GeometryError(input.string() + ": " + stage_name(static_cast<Stage>(s)) + ": " + what);
  } catch (const ResourceError& e) {
    std::error_code ignored;
    if (!unchecked.empty()) std::filesystem::remove(unchecked, ignored);
    if (std::string_view(e.what()).starts_with(input.string())) throw;
    throw ResourceError(input.string() + ": " + e.what());
  } catch (...) {
    std::error_code ignored;
    if (!unchecked.empty()) std::filesystem::remove(unchecked, ignored);
    throw;
  }
  if (!unchecked.empty()) publish_checked_output(unchecked, input, options, out.check);
  for (auto* points : {&out.input.mesh.points, &out.tprime.mesh.points, &out.recombined.mesh.points,
                       &out.remesh.border.points, &out.pointset.points.points})
    translate(*points, run.origin);
  out.peak_memory_bytes = peak_rss_bytes();
  out.total_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return out;
}

}  // namespace hexflow::graph
