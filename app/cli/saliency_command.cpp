#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "finite_range.hpp"
#include "image_maps.hpp"
#include "pats/vision/ucm.hpp"

namespace pats::cli {
namespace {

std::string variantHelp() {
  std::string s = "PaTS variant (RaDiG sigma term and contrast reading); one of:";
  for (const auto& v : pats::vision::variants()) s += " " + v.name;
  return s + " (default: " + pats::vision::variants().front().name + ")";
}

void addMapCommand(CLI::App& app, const char* name, const char* help, bool saliency) {
  auto job = std::make_shared<MapJob>();
  auto variant = std::make_shared<std::string>(pats::vision::variants().front().name);
  auto sheet = std::make_shared<std::string>();
  auto quantum = std::make_shared<float>(pats::vision::SegmenterOptions{}.gradientQuantum);
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->add_option("--out", job->outDir, "Output folder (created if missing)")->required();
  cmd->add_option("--variant", *variant, variantHelp());
  cmd->add_option("--sheet", *sheet, "Also write a contact sheet (image beside map) to this PNG");
  cmd->add_option("--gradient-quantum", *quantum,
                  "Gradient step (Lab units) before the watershed; 0 = exact")
      ->check(finiteRange(0.0, 100.0));
  cmd->add_option("inputs", job->inputs,
                  "Image files or folders of images (each up to 50 megapixels). Each map is "
                  "DIR/<stem>.png: two inputs with one stem (a/x.jpg, b/x.png) are refused before "
                  "any work, as is a map that would overwrite its input")
      ->required();
  job->label = name;
  if (saliency) {
    job->render = [](const pats::vision::Segmentation& s) {
      return pats::vision::renderSaliency(s.tree, s.saliency);
    };
  } else {
    job->render = [](const pats::vision::Segmentation& s) {
      return pats::vision::renderUcm(s.tree);
    };
  }
  cmd->callback([job, variant, sheet, quantum] {
    job->options = pats::vision::variantByName(*variant).options;
    job->options.gradientQuantum = *quantum;
    job->sheet = *sheet;
    const int rc = runMapJob(*job);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace

void addSaliencyCommand(CLI::App& app) {
  addMapCommand(app, "saliency",
                "Write PaTS saliency maps DIR/<stem>.png (8-bit, input size, 255 = most salient)",
                true);
}

void addUcmCommand(CLI::App& app) {
  addMapCommand(app, "ucm", "Write ultrametric contour maps DIR/<stem>.png (8-bit)", false);
}

}  // namespace pats::cli
