// `metamorph extract FILE.morph --at T | --frames N | --source-to-target -o OUT`: frames rebuilt
// from a morph file, or where it sends each source vertex.

#include <cctype>
#include <memory>

#include "core/errors.h"
#include "core/output_files.h"
#include "frames/morph_file.h"
#include "frames/morph_glb.h"
#include "io/mesh_io.h"
#include "io/point_map_file.h"
#include "pipeline/morph_job.h"
#include "subcommand.h"

namespace metamorph {
namespace {

namespace fs = std::filesystem;

bool is_glb_path(const fs::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".glb";
}

struct ExtractArgs {
  std::string file, output;
  double at = 0.0;
  int frames = 0;
  bool source_to_target = false;
  GlbOptions glb;
  bool force = false;
};

int run_source_to_target(const ExtractArgs& a, const CLI::App& extract) {
  if (extract.count("--fps") || a.glb.compress)
    throw UsageError("--source-to-target writes a text map: no --fps or --glb-compress");
  check_output_path(a.output, OutputKind::file, a.force);
  write_point_map(a.output, source_vertex_images(read_morph_file(a.file).morph));
  return 0;
}

int run_extract(const ExtractArgs& a, const CLI::App& extract) {
  if (a.source_to_target) return run_source_to_target(a, extract);
  const bool at = extract.count("--at") > 0;
  if (!at && a.frames == 0)
    throw UsageError("extract needs --at T, --frames N or --source-to-target");
  if (at && !(a.at >= 0.0 && a.at <= 1.0))
    throw UsageError("--at " + format_double(a.at) + " is outside [0, 1]");
  if (!is_glb_path(a.output)) {
    if (!at || extract.count("--fps") || a.glb.compress)
      throw UsageError("--frames, --fps and --glb-compress write a .glb: -o NAME.glb");
    mesh_format_from_path(a.output);  // a clear error before the work
  }
  const std::vector<double> times = at ? std::vector<double>{a.at} : regular_frame_times(a.frames);
  if (is_glb_path(a.output)) glb_frame_seconds(a.glb, times.size());
  check_output_path(a.output, OutputKind::file, a.force);
  const LoadedMorph loaded = read_morph_file(a.file);
  if (is_glb_path(a.output))
    write_file_atomically(a.output, encode_loaded_morph_glb(loaded, times, a.glb));
  else
    write_mesh_atomically(a.output, loaded.frame_at(a.at).mesh);
  return 0;
}

}  // namespace

Subcommand add_extract_command(CLI::App& app) {
  auto a = std::make_shared<ExtractArgs>();
  CLI::App* extract = app.add_subcommand(
      "extract",
      "Write the frame at one time, or the whole morph as a .glb, from a morph file, identical "
      "to what 'morph' writes");
  extract->add_option("morph_file", a->file, "A .morph file written by 'metamorph morph'")
      ->required();
  CLI::Option* at_option =
      extract->add_option("--at", a->at, "Time in [0, 1]")->check(finite_number);
  extract
      ->add_option("--frames", a->frames,
                   "Number of frame intervals N: a .glb of t = i/N for i = 0..N (as 'morph "
                   "--frames N --format glb' writes it)")
      ->check(CLI::Range(1, 1000000))
      ->excludes(at_option);
  extract
      ->add_flag("--source-to-target", a->source_to_target,
                 "Write where the morph sends each source vertex instead of a frame: a text file, "
                 "line i = 'x y z' of source vertex i's end point on the target (the format of "
                 "'match''s source_to_target.txt)")
      ->excludes(at_option)
      ->excludes("--frames");
  extract
      ->add_option("-o,--output", a->output,
                   "File to write: a mesh (.ply, .obj or .off) for --at, a .glb for --frames "
                   "(or --at: a one-frame .glb), a .txt for --source-to-target")
      ->required();
  extract->add_option("--fps", a->glb.fps, fps_help)->check(finite_number);
  extract->add_flag("--glb-compress", a->glb.compress, compress_help);
  extract->add_flag("--force", a->force, force_help);
  return {extract, [a, extract] { return run_extract(*a, *extract); }};
}

}  // namespace metamorph
