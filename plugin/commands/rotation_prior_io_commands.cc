// rotation_prior_exporter / rotation_prior_importer: the rotation_priors table to and from the exchange
// formats of priors/prior_formats.h.
#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"

namespace colmapx {

int RunRotationPriorExporter(int argc, char** argv) {
  std::string database_path, output_path;
  RotationPriorExportOptions exporting;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("output_path", &output_path, "folder for the exported files");
  AddRotationPriorExportOptions(options, &exporting);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_prior_exporter", [&] {
    exporting.Check();
    const ExportedRotationPriors exported = ExportRotationPriors(database_path, output_path, exporting);
    for (const std::string& file : exported.files) std::cout << "Wrote " << file << std::endl;
    std::cout << "Exported " << exported.num_priors << " rotation priors (" << exporting.format << ")" << std::endl;
  });
}

int RunRotationPriorImporter(int argc, char** argv) {
  std::string database_path, input_path;
  RotationPriorImportOptions importing;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("input_path", &input_path, "folder with the files of one export");
  AddRotationPriorImportOptions(options, &importing);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_prior_importer", [&] {
    importing.Check();
    const size_t num_priors = ImportRotationPriors(database_path, input_path, importing);
    std::cout << "Imported " << num_priors << " rotation priors into " << database_path << std::endl;
  });
}

}  // namespace colmapx
