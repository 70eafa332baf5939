// rockgen — generate a rock from the command line: the same parameters, names and bytes as rockd.
//
//   rockgen --seed 7 --base icosa --iterations 5 -o rock.glb
//   rockgen --preset boulder --seed 3 --format obj -o -
//   rockgen --preset boulder --seed 3 --preview rock.png --shader granite --width 768
//
// Every parameter of rock/params.hpp is an option of the same name; the values go through the
// same parser as the HTTP query, so the errors read the same. Bad input exits 2 with one line.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "one_shot_heap.hpp"
#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/occlusion.hpp"
#include "rock/params.hpp"
#ifdef ROCKGEN_WITH_RENDER
#include "rock/render/gl_context.hpp"
#include "rock/render/mesh_renderer.hpp"
#include "rock/render/png.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/render/texture_bake.hpp"
#endif

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "rockgen: %s\n", message.c_str());
  return 2;
}

std::string extension_of(const std::string& path) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rockgen: procedural rocks by sphere inflation or corner chipping (Söderlund 2015), as GLB, glTF or OBJ.\n"
      "Parameters match the rockd HTTP query; ranges are hard limits.",
      "rockgen"};
  app.get_formatter()->column_width(34);

  // One option per row of the parameter tables; the values go to the same parser as HTTP's.
  std::map<std::string, std::string> given, preview_given;
  auto add_options = [&app](const auto& fields, std::map<std::string, std::string>& into, const char* group) {
    for (const auto& f : fields) {
      const std::string name(f.name), range = rock::range_text(f), fallback = rock::default_text(f);
      const std::string methods =
          f.applies == rock::Applies::all ? "" : "method=" + std::string(rock::to_string(f.applies)) + ": ";
      app.add_option_function<std::string>(
             "--" + name, [&into, name](const std::string& v) { into[name] = v; },
             methods + std::string(f.help) + " [" + range + "; default " + fallback + "]")
          ->type_name(f.type == rock::ParamType::enumeration ? "NAME" : "VALUE")
          ->group(group);
    }
  };
  add_options(rock::param_fields(), given, "Rock parameters");
  std::string preview_output;
#ifdef ROCKGEN_WITH_RENDER
  add_options(rock::render::preview_fields(), preview_given, "Preview parameters (with --preview)");
  app.add_option("--preview", preview_output, "also render a PNG preview with the thesis shaders (headless EGL)");
#endif
  std::string output;
  bool print_key = false;
  app.add_option("-o,--output", output, "output file; the format follows the extension or --format; '-' is stdout");
  app.add_flag("--print-key", print_key, "print the canonical key and text, then exit without generating");
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "print nothing on success");
  std::string preset_list = "Presets:\n";
  for (const auto& p : rock::presets()) preset_list += "  " + std::string(p.name) + ": " + std::string(p.help) + "\n";
  app.footer(preset_list);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see rockgen --help)");
  }

  if (!print_key && output.empty() && preview_output.empty())
    return fail("-o FILE or --preview FILE is required (use '-o -' for stdout)");
  if (!given.count("format") && !output.empty() && output != "-") {
    const std::string ext = extension_of(output);
    if (ext == "glb" || ext == "gltf" || ext == "obj")
      given["format"] = ext;
    else
      return fail("cannot tell the format from '" + output + "'; name it .glb, .gltf or .obj or pass --format");
  }

  std::vector<rock::RawParam> raw(given.begin(), given.end());
  const auto parsed = rock::parse_params(raw);
  if (!parsed) return fail(parsed.error().detail);
#ifdef ROCKGEN_WITH_RENDER
  std::vector<rock::RawParam> preview_raw(preview_given.begin(), preview_given.end());
  const auto preview = rock::render::parse_preview_params(preview_raw, parsed.value());
  if (!preview) return fail(preview.error().detail);
  if (!preview_given.empty() && preview_output.empty()) return fail("preview parameters need --preview FILE");
#endif
  const rock::Params& params = parsed.value();
  const rock::CanonicalKey key = rock::canonical_key(params);
  if (print_key) {
    std::cout << key.hex() << ' ' << key.text << '\n';
    return 0;
  }

  // About 110 bytes of heap per triangle at its peak (iterations 7: 36 MiB), with room for the
  // encoder's buffers.
  rockgen::reserve_huge_page_heap(160 * rock::triangle_count(params) + (8 << 20));
  const auto start = std::chrono::steady_clock::now();
  const rock::Mesh mesh = rock::generate(params);
#ifdef ROCKGEN_WITH_RENDER
  // One GL context for the preview and the bake, made only when one of them is asked for.
  std::unique_ptr<rock::render::GlContext> context;
  std::unique_ptr<rock::render::MeshRenderer> renderer;
  auto have_renderer = [&](const char* what) {
    if (renderer) return true;
    std::string error;
    context = rock::render::GlContext::create(&error);
    renderer = context ? rock::render::MeshRenderer::create(&error) : nullptr;
    if (!renderer) std::fprintf(stderr, "rockgen: cannot %s: %s\n", what, error.c_str());
    return renderer != nullptr;
  };
  if (!preview_output.empty()) {
    if (!have_renderer("render a preview")) return 1;
    std::string gl_error;
    // A textured rock's preview shows its file's maps (rock/render/preview_params.hpp: draws_maps).
    const rock::render::Image image =
        preview.value().draws_maps()
            ? renderer->render_textured(mesh, *rock::textured_surface(mesh, params), rock::vertex_occlusion(mesh),
                                        rock::render::bake_params(params), preview.value(), nullptr, &gl_error)
            : renderer->render(mesh, preview.value(), nullptr, &gl_error);
    if (!gl_error.empty()) {
      std::fprintf(stderr, "rockgen: the preview could not be rendered: %s\n", gl_error.c_str());
      return 1;
    }
    const std::string png = rock::render::encode_png(image);
    std::ofstream file(preview_output, std::ios::binary);
    file.write(png.data(), static_cast<std::streamsize>(png.size()));
    file.close();
    if (png.empty() || !file) return fail("cannot write '" + preview_output + "'");
    if (!quiet)
      std::fprintf(stderr, "rockgen: wrote %s (%dx%d, %s on %s)\n", preview_output.c_str(), preview.value().width,
                   preview.value().height, std::string(rock::render::to_string(preview.value().shader)).c_str(),
                   context->renderer().c_str());
    if (output.empty()) return 0;
  }
#endif
  std::string body;
  if (rock::texture_pixels(params.textures) > 0) {
#ifdef ROCKGEN_WITH_RENDER
    if (!have_renderer("bake textures")) return 1;
    rock::render::RendererBaker baker(*renderer, !quiet);
    auto textured = rock::encode_textured_rock(mesh, params, baker);
    if (!textured) return fail("the textures could not be baked: " + baker.error);
    body = std::move(*textured);
    if (!quiet)
      std::fprintf(stderr,
                   "rockgen: baked %d² maps into %zu charts (%.0f %% of the square) on %s: draw %.1f ms, "
                   "readback %.1f ms, dilation %.1f ms, PNG %.1f ms\n",
                   baker.params.size, baker.charts, 100 * baker.utilisation, context->renderer().c_str(),
                   baker.timing.draw_ms, baker.timing.readback_ms, baker.timing.dilate_ms, baker.timing.encode_ms);
#else
    return fail("textures need the renderer, and this rockgen was built without it (ROCK_BUILD_RENDER=OFF)");
#endif
  } else {
    body = rock::encode_rock(mesh, params);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  if (output == "-") {
    std::cout.write(body.data(), static_cast<std::streamsize>(body.size()));
    std::cout.flush();
    if (!std::cout) return fail("writing to stdout failed");
  } else {
    std::ofstream file(output, std::ios::binary);
    file.write(body.data(), static_cast<std::streamsize>(body.size()));
    file.close();
    if (!file) return fail("cannot write '" + output + "'");
  }
  if (!quiet && output != "-")
    std::fprintf(stderr, "rockgen: wrote %s (%zu triangles, %zu bytes, key %s) in %.1f ms\n", output.c_str(),
                 mesh.triangles.size(), body.size(), key.hex().c_str(), ms);
  return 0;
}
