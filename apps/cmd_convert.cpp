// plcbc convert LAW OUT: the same law in the format OUT's name selects (.bin: the compact binary
// file, else JSON); also upgrades an older binary version to the current one.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "common/output_path.h"
#include "pwa/law_io.h"

namespace {

struct ConvertArgs {
  std::string law, out;
};

void run_convert(const ConvertArgs& a) {
  plcbc::require_distinct(a.out, a.law, "the law file");
  const plcbc::PwaLaw law = plcbc::load_law(a.law);
  plcbc::save_law(law, a.out);
  std::cout << a.law << " -> " << a.out << " (" << law.regions.size() << " regions, "
            << (plcbc::is_binary_law_path(a.out) ? "binary" : "JSON") << ", "
            << std::filesystem::file_size(a.out) << " bytes)\n";
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* s = root.add_subcommand(
      "convert", "Rewrite a law file as JSON or as the compact binary file (by OUT's name)");
  s->add_option("law", args->law, "Law file (.json or .bin)")->required();
  s->add_option("out", args->out, "File to write: a name ending in .bin is binary, else JSON")
      ->required();
  s->callback([args] { run_convert(*args); });
});

}  // namespace
