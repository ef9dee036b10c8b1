// plcbc export LAW.json --format c -o law.h [--prefix plcbc] [--locator bst|sequential]
#include <iostream>
#include <map>
#include <memory>

#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "pwa/export_c.h"
#include "pwa/law_io.h"

namespace {

struct ExportArgs {
  std::string law, out, format = "c";
  plcbc::CExportSettings settings;
};

void run_export(const ExportArgs& a) {
  if (a.format != "c") throw plcbc::InputError("export: unknown --format '" + a.format + "' (c)");
  plcbc::require_distinct(a.out, a.law, "the law file");
  const plcbc::PwaLaw law = plcbc::load_law(a.law);
  plcbc::write_file_atomic(a.out, plcbc::export_c(law, a.settings));
  std::cout << a.law << " -> " << a.out << " (" << law.regions.size() << " regions, prefix "
            << a.settings.prefix << ")\n";
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* s = root.add_subcommand("export", "Write a law as a self-contained C99 header");
  s->add_option("law", args->law, "Law file (JSON)")->required();
  s->add_option("-o,--output", args->out, "Header file to write")->required();
  s->add_option("--format", args->format, "Output format (only c)");
  s->add_option("--prefix", args->settings.prefix, "C identifier prefix (default plcbc)");
  const std::map<std::string, plcbc::Locator> locators{{"bst", plcbc::Locator::Bst},
                                                       {"sequential", plcbc::Locator::Sequential}};
  s->add_option("--locator", args->settings.locator, "Search in C: bst (default) or sequential")
      ->transform(CLI::CheckedTransformer(locators, CLI::ignore_case));
  s->callback([args] { run_export(*args); });
});

}  // namespace
